left: {fx: 500, fy: 500, cx: 160, cy: 120}
right: {fx: 500, fy: 500, cx: 170, cy: 120}
translation_mm: [-100, 0, 0]
rectified: true
