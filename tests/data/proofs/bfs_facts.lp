root(r). node(r). node(a). node(b). node(c). node(d). node(e).
edge(r,a). edge(a,b). edge(b,c). edge(c,r). edge(b,d). edge(d,e). edge(e,a).
