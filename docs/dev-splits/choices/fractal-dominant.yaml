strategies:
  fractal: {register: dominant}
