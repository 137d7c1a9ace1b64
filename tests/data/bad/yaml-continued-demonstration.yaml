name: x
demonstrations:
  - A B
   - B A
