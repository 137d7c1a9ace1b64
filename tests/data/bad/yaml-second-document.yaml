demonstrations: [F(1)]
---
demonstrations: [F(2)]
