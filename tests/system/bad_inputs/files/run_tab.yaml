name: tab
frames:
	pairs: []
