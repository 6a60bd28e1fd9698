cell: ''
robots:
  - {name: '', urdf: ''}
