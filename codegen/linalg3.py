"""3-vectors and 3x3 matrices (nested lists) for folding model constants at synthesis time.

Pure Python on purpose: the generator folds a handful of small products per segment, and importing
numpy would cost more than all of them (0.1 s of a 0.4 s synthesis)."""


def eye():
    return [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]


def zeros():
    return [[0.0] * 3 for _ in range(3)]


def mat(rows):
    return [[float(x) for x in r] for r in rows]


def vec(v):
    return [float(x) for x in v]


def transpose(A):
    return [[A[j][i] for j in range(3)] for i in range(3)]


def matmul(A, B):
    return [[sum(A[i][k] * B[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def matvec(A, v):
    return [sum(A[i][k] * v[k] for k in range(3)) for i in range(3)]


def add(a, b):
    return [x + y for x, y in zip(a, b)]


def sub(a, b):
    return [x - y for x, y in zip(a, b)]


def scale(s, a):
    return [s * x for x in a]


def madd(A, B, s=1.0):
    """A + s B for matrices."""
    return [[A[i][j] + s * B[i][j] for j in range(3)] for i in range(3)]


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def parallel_axis(c, m):
    """m (|c|^2 1 - c c^T): the inertia of a point mass m at c about the origin."""
    cc = dot(c, c)
    return [[m * ((cc if i == j else 0.0) - c[i] * c[j]) for j in range(3)] for i in range(3)]


def det(A):
    return (A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1])
            - A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0])
            + A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]))


def is_rotation(R, tol=1e-6):
    RRt = matmul(R, transpose(R))
    return all(abs(RRt[i][j] - (1.0 if i == j else 0.0)) <= tol for i in range(3) for j in range(3)) and det(R) > 0


def flat(A):
    return [A[i][j] for i in range(3) for j in range(3)]
