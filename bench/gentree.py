"""A random N-joint kinematic tree as a URDF, for the synthesis-speed curve (imported with
translator.urdf.import_urdf, so the JSON-LD is exactly what the importer emits for real robots).

    .venv/bin/python bench/gentree.py N OUT.urdf [SEED]

Every link has a valid inertia (positive definite, triangle inequality); joints are revolute about x, y or
z, with a few prismatic and unaligned-axis ones; every 10th link hangs off a fixed joint, so segments with
several links appear too.  Parents are drawn from the last few links, giving long branches with forks
(depth ~ N/3), not a star.
"""
import math
import random
import sys
from pathlib import Path


def _inertial(r):
    m = r.uniform(0.2, 5.0)
    a, b, c = (r.uniform(0.5, 2.0) * m * 1e-3 for _ in range(3))
    ixx, iyy, izz = b + c, a + c, a + b          # principal moments of some body: triangle inequality holds
    off = 0.05 * min(ixx, iyy, izz)
    com = [r.uniform(-0.05, 0.05) for _ in range(3)]
    return (f'    <inertial><origin xyz="{com[0]:.6f} {com[1]:.6f} {com[2]:.6f}" rpy="0 0 0"/>'
            f'<mass value="{m:.6f}"/><inertia ixx="{ixx:.8f}" ixy="{r.uniform(-off, off):.8f}" '
            f'ixz="{r.uniform(-off, off):.8f}" iyy="{iyy:.8f}" iyz="{r.uniform(-off, off):.8f}" izz="{izz:.8f}"/>'
            f'</inertial>\n')


def tree_urdf(n, seed=0):
    r = random.Random(seed)
    out = [f'<?xml version="1.0"?>\n<robot name="tree{n}">\n', '  <link name="base">\n', _inertial(r), "  </link>\n"]
    links = ["base"]
    movable = 0
    k = 0
    while movable < n:
        k += 1
        parent = links[max(0, len(links) - 1 - r.randrange(3))]
        child = f"l{k}"
        fixed = k % 10 == 0
        xyz = " ".join(f"{r.uniform(-0.2, 0.2):.5f}" for _ in range(3))
        rpy = " ".join(f"{r.choice([0.0, math.pi / 2, -math.pi / 2, r.uniform(-math.pi, math.pi)]):.6f}"
                       for _ in range(3))
        out += [f'  <link name="{child}">\n', _inertial(r), "  </link>\n"]
        if fixed:
            out.append(f'  <joint name="j{k}" type="fixed"><parent link="{parent}"/><child link="{child}"/>'
                       f'<origin xyz="{xyz}" rpy="{rpy}"/></joint>\n')
        else:
            movable += 1
            kind = "prismatic" if r.random() < 0.1 else "revolute"
            if r.random() < 0.1:
                v = [r.gauss(0, 1) for _ in range(3)]
                s = math.sqrt(sum(x * x for x in v))
                axis = " ".join(f"{x / s:.9f}" for x in v)
            else:
                axis = r.choice(["1 0 0", "0 1 0", "0 0 1", "0 0 -1"])
            out.append(f'  <joint name="j{k}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
                       f'<origin xyz="{xyz}" rpy="{rpy}"/><axis xyz="{axis}"/>'
                       f'<limit lower="-3" upper="3" effort="100" velocity="5"/></joint>\n')
        links.append(child)
    out.append("</robot>\n")
    return "".join(out)


def write_tree_urdf(path, n, seed=0):
    path = Path(path)
    path.write_text(tree_urdf(n, seed))
    return path


if __name__ == "__main__":
    n, out = int(sys.argv[1]), sys.argv[2]
    write_tree_urdf(out, n, int(sys.argv[3]) if len(sys.argv) > 3 else 0)
