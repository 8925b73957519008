plant:
  length_ft: [unclosed
