start(a). node(a). node(b). node(c). node(d). node(e).
edge(a,b). edge(b,a). edge(c,d).
