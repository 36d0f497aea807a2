edge(a,b). edge(b,c). edge(a,c). edge(c,d). edge(d,a).
