node(a). node(b). node(c). node(d).
edge(a,b). edge(a,c). edge(b,c). edge(c,a).
w(a,b,3). w(a,c,-5). w(b,c,7). w(c,a,"x").
