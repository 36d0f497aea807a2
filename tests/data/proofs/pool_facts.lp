start(1).
pick(1, a).
pick(2, c).
pick(3, b).
