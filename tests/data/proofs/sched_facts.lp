task("c1", scale, x, v(a)). task("c1", scale, y, v(b)).
task("c2", add, x, v(b)). task("c2", add, z, v(k)). task("c2", add, y, v(out)).
task("c3", scale, x, v(a)). task("c3", scale, y, v(unused)).
stage("c1", 1). stage("c2", 2). stage("c3", 1).
constant(v(k), two).
wanted(v(out)).
