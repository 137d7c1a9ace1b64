threshold: 1.5
demonstrations:
  - F(1)
