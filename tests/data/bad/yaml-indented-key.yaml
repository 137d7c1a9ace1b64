name: x
 demonstrations:
  - A B
