demonstrations:
  - F(1) St(1)
  - ""
