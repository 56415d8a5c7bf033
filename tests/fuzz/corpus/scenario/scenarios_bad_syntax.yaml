robot: [
