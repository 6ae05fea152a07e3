#!/usr/bin/python3
"""Writes the robot-description fixtures that stand in for published URDFs:

- arm_description/: a six-axis industrial arm laid out as a ROS package
  (package.xml, urdf/, meshes/), fixed to the world, with binary STL collision
  meshes and COLLADA visual meshes (one in millimetres, unit meter="0.001"),
  referenced as package://arm_description/meshes/...
- humanoid50.urdf: a floating humanoid-like tree of 50 links (pelvis, torso,
  neck, head, two arms with hands of five three-link fingers, two legs with
  toes) of boxes, cylinders and spheres.

Run from anywhere: /usr/bin/python3 tests/robot3d/data/make_fixtures.py
"""
import math
import pathlib
import struct

HERE = pathlib.Path(__file__).resolve().parent


def box_triangles(sx, sy, sz, cx=0.0, cy=0.0, cz=0.0):
    hx, hy, hz = sx / 2, sy / 2, sz / 2
    v = [(cx + x * hx, cy + y * hy, cz + z * hz) for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]
    faces = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    tris = []
    for a, b, c, d in faces:
        tris += [(v[a], v[b], v[c]), (v[a], v[c], v[d])]
    return tris


def cylinder_triangles(radius, length, segments=16, axis="z"):
    tris = []
    h = length / 2
    ring = [(radius * math.cos(2 * math.pi * k / segments), radius * math.sin(2 * math.pi * k / segments))
            for k in range(segments)]
    for k in range(segments):
        (x0, y0), (x1, y1) = ring[k], ring[(k + 1) % segments]
        tris += [((0, 0, h), (x0, y0, h), (x1, y1, h)), ((0, 0, -h), (x1, y1, -h), (x0, y0, -h)),
                 ((x0, y0, -h), (x1, y1, -h), (x1, y1, h)), ((x0, y0, -h), (x1, y1, h), (x0, y0, h))]
    if axis == "x":
        tris = [tuple((p[2], p[1], -p[0]) for p in t) for t in tris]
    return tris


def write_stl(path, tris):
    with open(path, "wb") as f:
        f.write(b"robot3d test fixture".ljust(80, b" "))
        f.write(struct.pack("<I", len(tris)))
        for t in tris:
            f.write(struct.pack("<3f", 0, 0, 0))
            for p in t:
                f.write(struct.pack("<3f", *p))
            f.write(struct.pack("<H", 0))


def write_dae(path, tris, meter=1.0):
    scale = 1.0 / meter
    verts = [c * scale for t in tris for p in t for c in p]
    idx = " ".join(str(i) for i in range(3 * len(tris)))
    path.write_text(f'''<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="{'millimeter' if meter != 1 else 'meter'}" meter="{meter}"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries>
    <geometry id="shape" name="shape">
      <mesh>
        <source id="shape-positions">
          <float_array id="shape-positions-array" count="{len(verts)}">{" ".join("%.6g" % v for v in verts)}</float_array>
          <technique_common>
            <accessor source="#shape-positions-array" count="{len(verts) // 3}" stride="3">
              <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
            </accessor>
          </technique_common>
        </source>
        <vertices id="shape-vertices"><input semantic="POSITION" source="#shape-positions"/></vertices>
        <triangles count="{len(tris)}">
          <input semantic="VERTEX" source="#shape-vertices" offset="0"/>
          <p>{idx}</p>
        </triangles>
      </mesh>
    </geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="scene"><node id="shape-node"><instance_geometry url="#shape"/></node></visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
''')


def inertia_box(m, x, y, z):
    return m / 12 * (y * y + z * z), m / 12 * (x * x + z * z), m / 12 * (x * x + y * y)


def inertial(m, xyz, i):
    return (f'<inertial><origin xyz="{xyz}"/><mass value="{m}"/>'
            f'<inertia ixx="{i[0]:.6g}" ixy="0" ixz="0" iyy="{i[1]:.6g}" iyz="0" izz="{i[2]:.6g}"/></inertial>')


def make_arm():
    pkg = HERE / "arm_description"
    (pkg / "meshes").mkdir(parents=True, exist_ok=True)
    (pkg / "urdf").mkdir(parents=True, exist_ok=True)
    (pkg / "package.xml").write_text('<?xml version="1.0"?>\n<package format="2">\n  <name>arm_description</name>\n'
                                     '  <version>1.0.0</version>\n  <description>six-axis arm test fixture</description>\n'
                                     '  <maintainer email="none@localhost">robot3d tests</maintainer>\n'
                                     '  <license>BSD</license>\n</package>\n')
    # link: name, mass, collision mesh (size, centre), joint origin to next, axis
    links = [
        ("base_link", 4.0, ("cyl", 0.12, 0.1, 0.05)),
        ("shoulder_link", 3.7, ("box", 0.14, 0.14, 0.16, 0.08)),
        ("upper_arm_link", 8.4, ("box", 0.1, 0.1, 0.45, 0.225)),
        ("forearm_link", 2.3, ("box", 0.08, 0.08, 0.39, 0.195)),
        ("wrist_1_link", 1.2, ("box", 0.07, 0.07, 0.1, 0.05)),
        ("wrist_2_link", 1.2, ("box", 0.07, 0.07, 0.1, 0.05)),
        ("wrist_3_link", 0.25, ("cyl", 0.04, 0.04, 0.02)),
    ]
    joints = [
        ("shoulder_pan_joint", "0 0 0.1", "0 0 1", 150, 3.15),
        ("shoulder_lift_joint", "0 0 0.16", "0 1 0", 150, 3.15),
        ("elbow_joint", "0 0 0.45", "0 1 0", 150, 3.15),
        ("wrist_1_joint", "0 0 0.39", "0 1 0", 28, 3.2),
        ("wrist_2_joint", "0 0 0.1", "0 0 1", 28, 3.2),
        ("wrist_3_joint", "0 0 0.1", "0 1 0", 28, 3.2),
    ]
    out = ['<?xml version="1.0"?>',
           '<!-- six-axis industrial arm, a fixture shaped like published arm descriptions:',
           '     fixed to the world, STL collision meshes, COLLADA visuals, package:// paths -->',
           '<robot name="arm">', '  <link name="world"/>',
           '  <joint name="world_joint" type="fixed"><parent link="world"/><child link="base_link"/>'
           '<origin xyz="0 0 0" rpy="0 0 0"/></joint>']
    for k, (name, mass, shape) in enumerate(links):
        if shape[0] == "cyl":
            _, r, l, cz = shape
            tris = [tuple((p[0], p[1], p[2] + cz) for p in t) for t in cylinder_triangles(r, l)]
            size = (2 * r, 2 * r, l)
        else:
            _, sx, sy, sz, cz = shape
            tris = box_triangles(sx, sy, sz, cz=cz)
            size = (sx, sy, sz)
        write_stl(pkg / "meshes" / f"{name}.stl", tris)
        # the shoulder's visual is in millimetres, as CAD exports often are
        meter = 0.001 if name == "shoulder_link" else 1.0
        write_dae(pkg / "meshes" / f"{name}.dae", tris, meter)
        i = inertia_box(mass, *size)
        out.append(f'  <link name="{name}">\n    {inertial(mass, f"0 0 {cz}", i)}\n'
                   f'    <visual><geometry><mesh filename="package://arm_description/meshes/{name}.dae"/></geometry></visual>\n'
                   f'    <collision><geometry><mesh filename="package://arm_description/meshes/{name}.stl"/></geometry></collision>\n'
                   '  </link>')
    for k, (name, xyz, axis, effort, velocity) in enumerate(joints):
        out.append(f'  <joint name="{name}" type="revolute"><parent link="{links[k][0]}"/><child link="{links[k + 1][0]}"/>'
                   f'<origin xyz="{xyz}" rpy="0 0 0"/><axis xyz="{axis}"/>'
                   f'<limit lower="-6.2832" upper="6.2832" effort="{effort}" velocity="{velocity}"/>'
                   '<dynamics damping="0.5" friction="0.1"/></joint>')
    out.append('</robot>\n')
    (pkg / "urdf" / "arm.urdf").write_text("\n".join(out))


def make_humanoid():
    links, joints = [], []

    def link(name, mass, geom, xyz="0 0 0"):
        if geom[0] == "box":
            i = inertia_box(mass, *geom[1:])
            g = f'<box size="{geom[1]} {geom[2]} {geom[3]}"/>'
        elif geom[0] == "cyl":
            r, l = geom[1], geom[2]
            i = (mass * (3 * r * r + l * l) / 12, mass * (3 * r * r + l * l) / 12, mass * r * r / 2)
            g = f'<cylinder radius="{r}" length="{l}"/>'
        else:
            r = geom[1]
            i = (0.4 * mass * r * r,) * 3
            g = f'<sphere radius="{r}"/>'
        links.append(f'  <link name="{name}">{inertial(mass, xyz, i)}'
                     f'<visual><origin xyz="{xyz}"/><geometry>{g}</geometry></visual>'
                     f'<collision><origin xyz="{xyz}"/><geometry>{g}</geometry></collision></link>')

    def joint(name, parent, child, xyz, axis="0 1 0", lo=-1.0, hi=1.0, effort=40, kind="revolute"):
        lim = f'<limit lower="{lo}" upper="{hi}" effort="{effort}" velocity="4"/>' if kind == "revolute" else ""
        joints.append(f'  <joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
                      f'<origin xyz="{xyz}"/><axis xyz="{axis}"/>{lim}<dynamics damping="0.2"/></joint>')

    link("pelvis", 8.0, ("box", 0.2, 0.3, 0.15))
    link("torso", 15.0, ("box", 0.2, 0.35, 0.4), "0 0 0.2")
    joint("waist", "pelvis", "torso", "0 0 0.08", "0 0 1", -0.8, 0.8, 100)
    link("neck", 1.0, ("cyl", 0.04, 0.08), "0 0 0.04")
    joint("neck_joint", "torso", "neck", "0 0 0.41", "0 0 1", -1.2, 1.2, 10)
    link("head", 4.0, ("sphere", 0.1), "0 0 0.1")
    joint("head_joint", "neck", "head", "0 0 0.08", "0 1 0", -0.6, 0.6, 10)
    for side, s in (("l", 1), ("r", -1)):
        link(f"{side}_shoulder", 1.5, ("sphere", 0.05))
        joint(f"{side}_shoulder_pitch", "torso", f"{side}_shoulder", f"0 {s * 0.23} 0.35", "0 1 0", -2, 2, 60)
        link(f"{side}_upper_arm", 2.0, ("cyl", 0.04, 0.28), "0 0 -0.14")
        joint(f"{side}_shoulder_roll", f"{side}_shoulder", f"{side}_upper_arm", "0 0 0", "1 0 0", -1.5, 1.5, 60)
        link(f"{side}_forearm", 1.2, ("cyl", 0.035, 0.25), "0 0 -0.125")
        joint(f"{side}_elbow", f"{side}_upper_arm", f"{side}_forearm", "0 0 -0.29", "0 1 0", -2.3, 0, 30)
        link(f"{side}_hand", 0.4, ("box", 0.08, 0.03, 0.08), "0 0 -0.04")
        joint(f"{side}_wrist", f"{side}_forearm", f"{side}_hand", "0 0 -0.26", "0 1 0", -1, 1, 8)
        for f in range(5):
            parent = f"{side}_hand"
            for k in range(3):
                name = f"{side}_finger{f}_{k}"
                link(name, 0.02, ("box", 0.012, 0.012, 0.025), "0 0 -0.0125")
                origin = f"{-0.032 + 0.016 * f} 0 -0.085" if k == 0 else "0 0 -0.027"
                joint(name + "_joint", parent, name, origin, "0 1 0", 0, 1.4, 1)
                parent = name
        link(f"{side}_thigh", 7.0, ("cyl", 0.06, 0.4), "0 0 -0.2")
        joint(f"{side}_hip", "pelvis", f"{side}_thigh", f"0 {s * 0.1} -0.08", "0 1 0", -1.5, 0.5, 150)
        link(f"{side}_shin", 3.5, ("cyl", 0.05, 0.38), "0 0 -0.19")
        joint(f"{side}_knee", f"{side}_thigh", f"{side}_shin", "0 0 -0.41", "0 1 0", 0, 2.3, 150)
        link(f"{side}_foot", 1.0, ("box", 0.2, 0.09, 0.05), "0.04 0 -0.025")
        joint(f"{side}_ankle", f"{side}_shin", f"{side}_foot", "0 0 -0.39", "0 1 0", -0.8, 0.8, 80)
        link(f"{side}_toe", 0.15, ("box", 0.05, 0.09, 0.03), "0.025 0 -0.015")
        joint(f"{side}_toe_joint", f"{side}_foot", f"{side}_toe", "0.14 0 -0.02", kind="fixed")
    assert len(links) == 50, len(links)
    text = ['<?xml version="1.0"?>',
            '<!-- a floating humanoid-like tree of 50 links, a fixture shaped like published humanoid',
            '     descriptions (many small finger links, fixed toes, damping on every joint) -->',
            '<robot name="humanoid50">'] + links + joints + ['</robot>\n']
    (HERE / "humanoid50.urdf").write_text("\n".join(text))


if __name__ == "__main__":
    make_arm()
    make_humanoid()
