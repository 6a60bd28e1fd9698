cell: c
robots:
	- name: r
  urdf: [
