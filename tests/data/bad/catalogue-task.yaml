behaviors:
  Br: {name: Lay bread slice, amounts: [1], unit: slice}
  Ch: {name: Add cheese, amounts: [1, 2], unit: slice}
demonstrations:
  - Br Ch Br
  - Br Ch(2) Br
