name: [bad
