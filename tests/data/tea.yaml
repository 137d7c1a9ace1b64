name: making tea
threshold: 0.5
behaviors:
  Bo: {name: Boil water, amounts: [1], unit: kettle}
  T:  {name: Add tea bag, amounts: [1], unit: bag}
  P:  {name: Pour water, amounts: [0.5, 1], unit: cup}
  W:  {name: Wait, amounts: [1, 2], unit: minute}
  R:  {name: Remove tea bag, amounts: [1], unit: bag}
  M:  {name: Add milk, amounts: [1], unit: splash}
  Su: {name: Add sugar, amounts: [1], unit: spoon}
  L:  {name: Add lemon, amounts: [1], unit: slice}
demonstrations:
  - Bo T P W(1) W(1) W(1) R M Su
  - T Bo P W(2) W(1) R Su M
  - Bo T P(0.5) P(0.5) W(1) W(2) R Su Su
  - Bo T P W(2) W(1) R M
  - T Bo P W(1) W(1) W(1) R L Su
