demonstrations: r1
