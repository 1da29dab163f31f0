#!/usr/bin/env python3
"""Writes the fuzz harnesses' seed corpus (tests/fuzz/corpus/<harness>/): small, valid files
of every format each loader reads, so that libFuzzer starts from inputs that reach deep into
the parsers. Pure Python (struct, zlib): no numpy or OpenCV needed. Run from anywhere:
`python3 scripts/make_fuzz_seeds.py`; the output is committed."""
import os
import struct
import zlib

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
OUT = os.path.join(ROOT, "tests", "fuzz", "corpus")


def put(harness, name, data):
    d = os.path.join(OUT, harness)
    os.makedirs(d, exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


# A 4 x 3 organized patch of points, 0.5 m in front of the camera, one NaN.
PTS = [(0.01 * u, 0.01 * v, 0.5 + 0.001 * u) for v in range(3) for u in range(4)]
PTS[5] = (float("nan"),) * 3


def pcd_header(fields, size, typ, count, width, height, data):
    return ("# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"
            f"FIELDS {' '.join(fields)}\nSIZE {' '.join(size)}\nTYPE {' '.join(typ)}\n"
            f"COUNT {' '.join(count)}\nWIDTH {width}\nHEIGHT {height}\n"
            f"VIEWPOINT 0 0 0 1 0 0 0\nPOINTS {width * height}\nDATA {data}\n")


def lzf_literal(raw):
    """LZF with literal runs only (control byte n-1, then n <= 32 bytes): valid for any reader."""
    out = bytearray()
    for i in range(0, len(raw), 32):
        chunk = raw[i:i + 32]
        out.append(len(chunk) - 1)
        out += chunk
    return bytes(out)


def pcd_seeds():
    xyz = ["x", "y", "z"]
    text = pcd_header(xyz, ["4"] * 3, ["F"] * 3, ["1"] * 3, 4, 3, "ascii")
    text += "".join(" ".join("nan" if c != c else f"{c:.4f}" for c in p) + "\n" for p in PTS)
    put("pcd", "ascii_xyz.pcd", text)
    rgb = [struct.unpack("<f", struct.pack("<I", (200 << 16) | (100 << 8) | i * 10))[0] for i in range(12)]
    body = b"".join(struct.pack("<ffff", *p, c) for p, c in zip(PTS, rgb))
    put("pcd", "binary_xyzrgb.pcd",
        pcd_header(xyz + ["rgb"], ["4"] * 4, ["F"] * 4, ["1"] * 4, 4, 3, "binary").encode() + body)
    # binary_compressed: the data field by field (all x, then all y, ...), LZF-compressed.
    fields = [b"".join(struct.pack("<f", p[k]) for p in PTS) for k in range(3)]
    raw = b"".join(fields)
    comp = lzf_literal(raw)
    put("pcd", "compressed_xyz.pcd",
        pcd_header(xyz, ["4"] * 3, ["F"] * 3, ["1"] * 3, 12, 1, "binary_compressed").encode() +
        struct.pack("<II", len(comp), len(raw)) + comp)
    normals = pcd_header(xyz + ["normal_x", "normal_y", "normal_z", "curvature"], ["4"] * 7, ["F"] * 7,
                         ["1"] * 7, 2, 1, "ascii") + "0 0 1 0 0 -1 0\n0.1 0 1 0 0 -1 0.01\n"
    put("pcd", "ascii_normals.pcd", normals)
    put("pcd", "ascii_mixed_types.pcd",
        pcd_header(xyz + ["label"], ["4", "4", "8", "2"], ["F", "F", "F", "U"], ["1"] * 4, 2, 1, "ascii") +
        "0 0 1 3\n0.1 0 1 4\n")
    put("pcd", "empty.pcd", pcd_header(xyz, ["4"] * 3, ["F"] * 3, ["1"] * 3, 0, 0, "ascii"))


def ply_seeds():
    pts = [p for p in PTS if p[0] == p[0]]
    head = "ply\nformat ascii 1.0\nelement vertex %d\nproperty float x\nproperty float y\nproperty float z\n"
    put("ply", "ascii_cloud.ply", head % len(pts) + "end_header\n" + "".join("%g %g %g\n" % p for p in pts))
    colour = ("ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty float x\nproperty float y\n"
              "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n"
              % len(pts)).encode() + b"".join(struct.pack("<fffBBB", *p, 10, 20, 30) for p in pts)
    put("ply", "binary_colour_cloud.ply", colour)
    big = ("ply\nformat binary_big_endian 1.0\nelement vertex %d\nproperty double x\nproperty double y\n"
           "property double z\nproperty float nx\nproperty float ny\nproperty float nz\nend_header\n"
           % len(pts)).encode() + b"".join(struct.pack(">dddfff", *p, 0, 0, -1) for p in pts)
    put("ply", "big_endian_normals.ply", big)
    v = [(0, 0, 0), (0.05, 0, 0), (0, 0.05, 0), (0, 0, 0.05)]
    f = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]
    mesh = ("ply\nformat ascii 1.0\ncomment a tetrahedron\nelement vertex 4\nproperty float x\nproperty float y\n"
            "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n" +
            "".join("%g %g %g\n" % p for p in v) + "".join("3 %d %d %d\n" % t for t in f))
    put("ply", "ascii_mesh.ply", mesh)
    binmesh = ("ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
               "property float z\nelement face 4\nproperty list uchar uint vertex_indices\nend_header\n").encode()
    binmesh += b"".join(struct.pack("<fff", *p) for p in v) + b"".join(struct.pack("<BIII", 3, *t) for t in f)
    put("ply", "binary_mesh.ply", binmesh)


def mesh_seeds():
    # First byte: even = OBJ, odd = STL (see fuzz_mesh.cpp).
    v = [(0, 0, 0), (0.05, 0, 0), (0, 0.05, 0), (0, 0, 0.05)]
    f = [(1, 3, 2), (1, 2, 4), (1, 4, 3), (2, 3, 4)]
    obj = "# tetrahedron\no tet\n" + "".join("v %g %g %g\n" % p for p in v) + "vn 0 0 1\n"
    obj += "".join("f %d//1 %d//1 %d//1\n" % t for t in f)
    put("mesh", "tetra.obj", b"\0" + obj.encode())
    quads = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
    quads += "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n"
    put("mesh", "cube_quads.obj", b"\0" + quads.encode())
    tris = [[v[a - 1] for a in t] for t in f]
    stl = "solid tet\n"
    for t in tris:
        stl += "facet normal 0 0 0\nouter loop\n" + "".join("vertex %g %g %g\n" % p for p in t)
        stl += "endloop\nendfacet\n"
    stl += "endsolid tet\n"
    put("mesh", "tetra_ascii.stl", b"\1" + stl.encode())
    binstl = b"binary tetra".ljust(80, b" ") + struct.pack("<I", len(tris))
    for t in tris:
        binstl += struct.pack("<3f", 0, 0, 0) + b"".join(struct.pack("<3f", *p) for p in t) + b"\0\0"
    put("mesh", "tetra_binary.stl", b"\1" + binstl)


def png(width, height, bit_depth, colour_type, rows):
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xffffffff)
    raw = b"".join(b"\0" + r for r in rows)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, bit_depth, colour_type, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def tiff(width, height, bits, sample_format, samples):
    """Baseline little-endian TIFF, one strip, no compression, one sample per pixel."""
    data = b"".join(struct.pack("<" + ("H" if bits == 16 else "f"), s) for s in samples)
    entries = [(256, 3, 1, width), (257, 3, 1, height), (258, 3, 1, bits), (259, 3, 1, 1), (262, 3, 1, 1),
               (273, 4, 1, 0), (277, 3, 1, 1), (278, 3, 1, height), (279, 4, 1, len(data)),
               (339, 3, 1, sample_format)]
    ifd_offset = 8
    data_offset = ifd_offset + 2 + 12 * len(entries) + 4
    ifd = struct.pack("<H", len(entries))
    for tag, typ, count, value in entries:
        if tag == 273:
            value = data_offset
        ifd += struct.pack("<HHI", tag, typ, count) + (struct.pack("<HH", value, 0) if typ == 3 else struct.pack("<I", value))
    ifd += struct.pack("<I", 0)
    return b"II*\0" + struct.pack("<I", ifd_offset) + ifd + data


def depth_seeds():
    # First byte: 0 = PNG, 1 = TIFF, 2 = EXR (see fuzz_depth.cpp).
    w, h = 8, 6
    depth_mm = [[0 if (u + v) % 7 == 0 else 500 + 3 * u for u in range(w)] for v in range(h)]
    rows16 = [b"".join(struct.pack(">H", d) for d in row) for row in depth_mm]
    put("depth", "depth16.png", b"\0" + png(w, h, 16, 0, rows16))
    put("depth", "grey8.png", b"\0" + png(w, h, 8, 0, [bytes(range(u * 30, u * 30 + w)) for u in range(h)]))
    put("depth", "rgb8.png", b"\0" + png(w, h, 8, 2, [bytes([u * 30, 100, 200] * w) for u in range(h)]))
    flat = [d for row in depth_mm for d in row]
    put("depth", "depth16.tif", b"\1" + tiff(w, h, 16, 1, flat))
    put("depth", "depth32f.tif", b"\1" + tiff(w, h, 32, 3, [d / 1000.0 for d in flat]))


def camera_info_seeds():
    put("camera_info", "ros.yaml", open(os.path.join(ROOT, "data", "samples", "glass", "camera_info.yaml")).read())
    put("camera_info", "ros_k.yaml", "image_width: 64\nimage_height: 48\nK: [50, 0, 31.5, 0, 50, 23.5, 0, 0, 1]\n")
    put("camera_info", "opencv.yaml",
        "%YAML:1.0\n---\nimage_width: 320\nimage_height: 240\ncamera_matrix: !!opencv-matrix\n   rows: 3\n"
        "   cols: 3\n   dt: d\n   data: [ 262.5, 0., 159.5, 0., 262.5, 119.5, 0., 0., 1. ]\n")
    put("camera_info", "opencv_size.yaml",
        "%YAML:1.0\n---\nimageSize: [ 320, 240 ]\ncameraMatrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n"
        "   dt: f\n   data: [ 262.5, 0., 159.5, 0., 262.5, 119.5, 0., 0., 1. ]\n")
    put("camera_info", "opencv.xml",
        '<?xml version="1.0"?>\n<opencv_storage>\n<image_width>320</image_width>\n<image_height>240</image_height>\n'
        '<camera_matrix type_id="opencv-matrix"><rows>3</rows><cols>3</cols><dt>d</dt>\n'
        '<data>262.5 0. 159.5 0. 262.5 119.5 0. 0. 1.</data></camera_matrix>\n</opencv_storage>\n')


def hand_seeds():
    for name in ("parallel", "human"):
        sidecar = open(os.path.join(ROOT, "data", "hands", name + ".yaml")).read()
        urdf = open(os.path.join(ROOT, "data", "hands", name + ".urdf")).read()
        lines = [("urdf: hand.urdf" if l.startswith("urdf:") else l) for l in sidecar.splitlines()]
        put("hand", name + ".hand", "\n".join(lines) + "\n%%URDF%%\n" + urdf)


def config_seeds():
    put("config", "empty.yaml", "")
    put("config", "some.yaml", "seed: 3\npopulation: 50\nfriction: 0.5\nhand: parallel\nrank-by: epsilon\n")
    put("config", "lists.yaml", "up: [0, -1, 0]\ncrop: [-1, -1, 0, 1, 1, 2]\nobject-pixel: [10, 20]\n")
    put("config", "paper.yaml", "paper: true\nevaluations: 2000\nplanner: sa\nthreads: 1\ntop: 3\nquiet: true\n")


if __name__ == "__main__":
    pcd_seeds()
    ply_seeds()
    mesh_seeds()
    depth_seeds()
    camera_info_seeds()
    hand_seeds()
    config_seeds()
    print("seeds written to", os.path.relpath(OUT, os.getcwd()))
