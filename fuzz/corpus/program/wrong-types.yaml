program: [p]
steps: {a: 1}
start_deg: 5
