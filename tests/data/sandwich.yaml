name: cheese sandwich
threshold: 0.5
behaviors:
  Br: {name: Lay bread slice, amounts: [1], unit: slice}
  Bu: {name: Spread butter, amounts: [1], unit: knife}
  Ha: {name: Add ham, amounts: [1], unit: slice}
  Tu: {name: Add tuna, amounts: [1], unit: spoon}
  Ch: {name: Add cheese, amounts: [1, 2], unit: slice}
  Le: {name: Add lettuce, amounts: [1], unit: leaf}
  To: {name: Add tomato, amounts: [1, 2], unit: slice}
  Sa: {name: Add salt, amounts: [1], unit: pinch}
  Cu: {name: Cut in half, amounts: [1], unit: cut}
demonstrations:
  - Br Bu Ha Ch Le To Br Cu
  - Br Ha Ch(2) Le To Br Cu
  - Br Bu Tu Ch Ch Le To(2) Br Cu
  - Br Tu Ch Le To Br Cu
  - Br Bu Ha Ch To Le Br Cu
  - Br Ha Ch Le To Sa Br Cu
