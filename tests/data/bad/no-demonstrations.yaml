name: no demonstrations here
behaviors:
  F: {amounts: [1]}
