threshold: -0.5
demonstrations:
  - F(1)
