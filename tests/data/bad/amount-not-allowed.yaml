behaviors:
  F: {name: Add Flour, amounts: [0.5, 1, 2], unit: cup}
demonstrations:
  - F(1) F(3)
