cell: c
---
cell: d
