behaviors:
  F: {amounts: [1]}
  F: {amounts: [2]}
demonstrations:
  - F(1)
