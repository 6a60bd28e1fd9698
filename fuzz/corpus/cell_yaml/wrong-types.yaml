cell: [a, b]
robots: {name: r}
scans: 5
stages: [1]
