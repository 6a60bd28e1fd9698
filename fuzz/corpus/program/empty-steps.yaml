program: p
steps: []
