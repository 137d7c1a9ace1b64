behaviors:
  F: {name: Add Flour, amounts: 1, unit: cup}
demonstrations: [F(1)]
