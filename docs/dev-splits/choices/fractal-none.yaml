strategies:
  fractal: {register: none}
