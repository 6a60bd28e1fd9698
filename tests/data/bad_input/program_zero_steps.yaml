program: nothing
steps: []
