strategies:
  fractal: {register: shake}
