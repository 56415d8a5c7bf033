physics: {dt: 0.001}
