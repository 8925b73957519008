plant:
  length_m: [unclosed
