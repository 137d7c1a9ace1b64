threshold: 0.5
demonstrations: [F(1)]
threshold: 1
