demonstrations:
  - F(1)
