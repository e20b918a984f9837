#!/usr/bin/python3
"""Writes the diffuse test rooms (OBJ + MTL + Tessera scene) that tests/bench/time_to_error.sh
measures beside the Cornell box: rooms of other proportions, light sizes and placements, and an
emitter that also reflects. Millimetres, y up; every wall's winding normal points into the room
(the side that reflects and, for a light, the side that emits). Run from this directory:
`/usr/bin/python3 make_rooms.py`; the files it writes are committed, so this is only needed to
change them.
"""

GREY = (0.7, 0.7, 0.7)
RED = (0.7, 0.15, 0.1)
GREEN = (0.15, 0.6, 0.15)


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def add(a, b):
    return tuple(x + y for x, y in zip(a, b))


class Obj:
    def __init__(self, name):
        self.name = name
        self.lines = []
        self.vertices = 0
        self.materials = {}

    def quad(self, obj_name, material, corner, e1, e2, facing):
        """A parallelogram corner, corner + e1, corner + e1 + e2, corner + e2, wound so that its
        normal points along `facing`."""
        if dot(cross(e1, e2), facing) < 0:
            e1, e2 = e2, e1
        n = cross(e1, e2)
        length = dot(n, n) ** 0.5
        n = tuple(x / length for x in n)
        self.lines.append(f"o {obj_name}")
        self.lines.append(f"usemtl {material}")
        for p in (corner, add(corner, e1), add(add(corner, e1), e2), add(corner, e2)):
            self.lines.append("v {:.1f} {:.1f} {:.1f}".format(*p))
        self.lines.append("vn {:.6f} {:.6f} {:.6f}".format(*n))
        v = self.vertices
        vn = len([l for l in self.lines if l.startswith("vn ")])
        self.lines.append(f"f {v + 1}//{vn} {v + 2}//{vn} {v + 3}//{vn}")
        self.lines.append(f"f {v + 1}//{vn} {v + 3}//{vn} {v + 4}//{vn}")
        self.vertices += 4

    def block(self, material, lo, hi):
        """An axis-aligned box standing in the room, faces outward."""
        (x0, y0, z0), (x1, y1, z1) = lo, hi
        w, h, d = x1 - x0, y1 - y0, z1 - z0
        self.quad("block_top", material, (x0, y1, z0), (w, 0, 0), (0, 0, d), (0, 1, 0))
        self.quad("block_front", material, (x0, y0, z0), (w, 0, 0), (0, h, 0), (0, 0, -1))
        self.quad("block_back", material, (x0, y0, z1), (w, 0, 0), (0, h, 0), (0, 0, 1))
        self.quad("block_left", material, (x0, y0, z0), (0, h, 0), (0, 0, d), (-1, 0, 0))
        self.quad("block_right", material, (x1, y0, z0), (0, h, 0), (0, 0, d), (1, 0, 0))

    def room(self, w, h, d):
        """A closed room [0,w] x [0,h] x [0,d]: red left wall (x = 0), green right wall, grey
        floor, ceiling, back and front walls."""
        self.quad("floor", "grey", (0, 0, 0), (w, 0, 0), (0, 0, d), (0, 1, 0))
        self.quad("ceiling", "grey", (0, h, 0), (w, 0, 0), (0, 0, d), (0, -1, 0))
        self.quad("back", "grey", (0, 0, d), (w, 0, 0), (0, h, 0), (0, 0, -1))
        self.quad("front", "grey", (0, 0, 0), (w, 0, 0), (0, h, 0), (0, 0, 1))
        self.quad("left", "red", (0, 0, 0), (0, h, 0), (0, 0, d), (1, 0, 0))
        self.quad("right", "green", (w, 0, 0), (0, h, 0), (0, 0, d), (-1, 0, 0))


def write(name, description, build, lights, camera):
    o = Obj(name)
    build(o)
    eye, target, fov = camera
    with open(f"{name}.mtl", "w") as f:
        f.write(f"# {description}: materials (linear Rec.709 RGB), Lambertian only.\n")
        for mat, kd in (("grey", GREY), ("red", RED), ("green", GREEN)):
            f.write(f"\nnewmtl {mat}\nKd {kd[0]} {kd[1]} {kd[2]}\nKs 0 0 0\nillum 1\n")
        for mat, (kd, ke) in lights.items():
            f.write(f"\n# one-sided emitter (winding-normal side); Ke = emitted radiance\n")
            f.write(f"newmtl {mat}\nKd {kd[0]} {kd[1]} {kd[2]}\nKe {ke[0]} {ke[1]} {ke[2]}\n"
                    "Ks 0 0 0\nillum 1\n")
    with open(f"{name}.obj", "w") as f:
        f.write(f"# {description}. Millimetres, y up; walls' normals point into the room.\n")
        f.write("# Written by make_rooms.py.\n")
        f.write(f"mtllib {name}.mtl\n")
        f.write("\n".join(o.lines) + "\n")
    with open(f"{name}.txtpb", "w") as f:
        f.write(f"# {description} (scenes/rooms/make_rooms.py).\n")
        f.write("# Cycles: --look-from {} --look-at {} --up 0,1,0 --fov {}\n".format(
            ",".join(str(x) for x in eye), ",".join(str(x) for x in target), fov))
        f.write("camera {\n")
        f.write("  position {{ x: {} y: {} z: {} }}\n".format(*eye))
        f.write("  look_at {{ x: {} y: {} z: {} }}\n".format(*target))
        f.write("  up { x: 0 y: 1 z: 0 }\n")
        f.write(f"  fov_degrees: {fov}\n  width: 128\n  height: 128\n}}\n")
        f.write(f'objects {{\n  name: "{name}"\n  mesh {{ path: "{name}.obj" }}\n}}\n')
        f.write("render {\n  integrator: INTEGRATOR_AUTO\n  samples_per_pixel: 16\n"
                "  max_depth: 64\n}\n")


def tall(o):
    o.room(1000, 2500, 1000)
    o.quad("light", "light", (400, 2499, 400), (200, 0, 0), (0, 0, 200), (0, -1, 0))
    o.block("grey", (550, 0, 450), (850, 700, 750))


def wide(o):
    o.room(3000, 1000, 2000)
    o.quad("light", "light", (1, 200, 600), (0, 600, 0), (0, 0, 1000), (1, 0, 0))
    o.block("grey", (1900, 0, 1000), (2400, 400, 1500))


def glow(o):
    o.room(1500, 1500, 1500)
    o.quad("panel", "glow", (100, 1, 700), (500, 0, 0), (0, 0, 500), (0, 1, 0))
    o.block("grey", (900, 0, 800), (1250, 500, 1150))


if __name__ == "__main__":
    write("tall_room", "A tall room lit by a small ceiling light, a block on the floor", tall,
          {"light": ((0, 0, 0), (40, 40, 32))}, ((500, 1250, 50), (500, 1250, 1000), 75))
    write("wide_room", "A wide, low room lit by a large light on its left wall, a block on the floor",
          wide, {"light": ((0, 0, 0), (2, 2, 1.6))}, ((1500, 500, 100), (1500, 500, 2000), 80))
    write("glow_floor", "A cubic room lit by a floor panel that emits and also reflects", glow,
          {"glow": ((0.5, 0.5, 0.5), (6, 6, 4.8))}, ((750, 750, 75), (750, 750, 1500), 75))
