#!/usr/bin/env python3
"""Write the gmsh 2.2 meshes of the stiff and extreme cases (prm/extreme/):

  slivers.msh   a 20 mm cube of 8^3 cells, six tetrahedra each, whose inner
                nodes are moved at random (seeded) until some tetrahedra are
                slivers: minimum dihedral angle below 5 degrees, all volumes
                positive;
  inverted.msh  the regular cube with one tetrahedron's vertex order swapped
                (negative volume): the run must refuse it at setup.

Coordinates in millimetres (the scenes set Mesh/Scale = 0.001)."""
import math, random, sys, os

def cube(n, size):
    h = size / n
    nodes = {}
    def node(i, j, k):
        key = (i, j, k)
        if key not in nodes:
            nodes[key] = len(nodes)
        return nodes[key]
    tets = []
    # Kuhn subdivision: six tetrahedra around the main diagonal of each cell.
    perms = [(0, 1, 2), (0, 2, 1), (1, 0, 2), (1, 2, 0), (2, 0, 1), (2, 1, 0)]
    for i in range(n):
        for j in range(n):
            for k in range(n):
                for p in perms:
                    c = [0, 0, 0]
                    t = [node(i, j, k)]
                    for axis in p:
                        c[axis] += 1
                        t.append(node(i + c[0], j + c[1], k + c[2]))
                    tets.append(t)
    x = [None] * len(nodes)
    for (i, j, k), idx in nodes.items():
        x[idx] = [i * h, j * h, k * h]
    inner = [idx for (i, j, k), idx in nodes.items()
             if 0 < i < n and 0 < j < n and 0 < k < n]
    return x, tets, inner

def sub(a, b): return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
def cross(a, b): return [a[1]*b[2]-a[2]*b[1], a[2]*b[0]-a[0]*b[2], a[0]*b[1]-a[1]*b[0]]
def dot(a, b): return a[0]*b[0] + a[1]*b[1] + a[2]*b[2]

def volume(x, t):
    return dot(sub(x[t[1]], x[t[0]]), cross(sub(x[t[2]], x[t[0]]), sub(x[t[3]], x[t[0]]))) / 6

def min_dihedral(x, t):
    p = [x[i] for i in t]
    faces = [(1, 2, 3), (0, 2, 3), (0, 1, 3), (0, 1, 2)]
    normals = []
    for f, opp in zip(faces, range(4)):
        nrm = cross(sub(p[f[1]], p[f[0]]), sub(p[f[2]], p[f[0]]))
        if dot(nrm, sub(p[opp], p[f[0]])) > 0:
            nrm = [-c for c in nrm]
        l = math.sqrt(dot(nrm, nrm))
        normals.append([c / l for c in nrm])
    ang = 180.0
    for a in range(4):
        for b in range(a + 1, 4):
            ang = min(ang, 180 - math.degrees(math.acos(max(-1, min(1, dot(normals[a], normals[b]))))))
    return ang

def fix_orientation(x, tets):
    for t in tets:
        if volume(x, t) < 0:
            t[1], t[2] = t[2], t[1]

def write(name, x, tets):
    with open(name, "w") as f:
        f.write("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n%d\n" % len(x))
        for i, p in enumerate(x):
            f.write("%d %.12g %.12g %.12g\n" % (i + 1, p[0], p[1], p[2]))
        f.write("$EndNodes\n$Elements\n%d\n" % len(tets))
        for e, t in enumerate(tets):
            f.write("%d 4 2 1 1 %d %d %d %d\n" % (e + 1, t[0] + 1, t[1] + 1, t[2] + 1, t[3] + 1))
        f.write("$EndElements\n")

out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "prm", "extreme", "meshes")
n, size = 8, 20.0
x, tets, inner = cube(n, size)
fix_orientation(x, tets)
write(os.path.join(out, "inverted.msh"), x, [t[:] if e != len(tets) // 2 else [t[0], t[2], t[1], t[3]] for e, t in enumerate(tets)])

rng = random.Random(20261213)
h = size / n
base = [p[:] for p in x]
for i in inner:
    y = base[i]
    for attempt in range(200):
        trial = [y[d] + rng.uniform(-0.45, 0.45) * h for d in range(3)]
        x[i] = trial
        if all(volume(x, t) > 1e-3 * h**3 for t in tets if i in t):
            break
        x[i] = y
angles = [min_dihedral(x, t) for t in tets]
slivers = sum(a < 5 for a in angles)
print("slivers.msh: %d tetrahedra, %d with a dihedral angle below 5 degrees, minimum %.2f degrees, min volume %.3g mm^3"
      % (len(tets), slivers, min(angles), min(volume(x, t) for t in tets)))
write(os.path.join(out, "slivers.msh"), x, tets)
