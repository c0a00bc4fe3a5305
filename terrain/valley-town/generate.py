#!/usr/bin/python3
"""Writes the valley-town sample data with GDAL's own tools (gdal-bin).

Run from anywhere: /usr/bin/python3 terrain/valley-town/generate.py

With `--tiles DIR` it writes only the two 1-degree tiles (N46E007.dt1 and N46E007.hgt,
about 2.9 MB each) into DIR. They are not kept in the repository: the tests make them in
the build folder with this option (the ctest fixture scene.valley_tiles).

Every file is made here from one analytic terrain (a valley running north-south with a
crest to its east, `height` below) and one generated town, so the formats can be checked
against each other: heights are metres above the EGM96 geoid.

  valley-utm.tif   GeoTIFF, UTM zone 32N (EPSG:32632), 10 m pixels, 10.4 km x 10.4 km, Float32
  N46E007.dt1      DTED level 1 (3 arc-seconds), the whole 1-degree tile, Int16 (--tiles)
  N46E007.hgt      SRTM .hgt (3 arc-seconds), the same tile, Int16 (--tiles)
  town.geojson     building footprints (polygons, some with courtyards) and roads (lines),
                   WGS84, OSM-style attributes: building, height, building:levels,
                   roof:shape, highway
  town.osm         the same town as OpenStreetMap XML (ways, multipolygon relations)
  town.osm.pbf     the same town as OpenStreetMap PBF (dense nodes, ways, relations)
  hangar.gltf      a U-shaped hangar (non-convex closed mesh), glTF 2.0, materials
                   "roof" and "walls"
  tower.gltf       an octagonal control tower (convex closed mesh), glTF 2.0
  tank.obj         a tank (convex closed mesh) as Wavefront OBJ with tank.mtl
"""
import base64
import json
import math
import os
import random
import struct
import subprocess
import sys
import tempfile
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
X0, Y0 = 385000.0, 5150700.0  # UTM 32N near 46.5 N, 7.5 E: the scene's origin


def axis(y):
    """Easting (relative) of the valley's floor line at northing y (relative)."""
    return 300.0 * math.sin(y / 1500.0)


def height(x, y):
    """Metres above EGM96 at UTM (X0 + x, Y0 + y)."""
    d = abs(x - axis(y))
    side = max(0.0, d - 250.0)
    h = 500.0 + 0.01 * y + 220.0 * (1.0 - math.exp(-(side / 600.0) ** 2))
    h += 40.0 * math.sin(x / 900.0) * math.cos(y / 1100.0) * (1.0 - math.exp(-(side / 300.0) ** 2))
    h += 160.0 * math.exp(-((x - 1500.0) ** 2 + (y - 500.0) ** 2) / 700.0 ** 2)  # the crest
    h += 150.0 * math.sin(x / 7000.0) * math.cos(y / 9000.0) * (1.0 - math.exp(-(d / 4000.0) ** 2))
    return h


def write_asc(path, x0, y0, cell, cols, rows, fn, fmt="%.2f"):
    with open(path, "w") as f:
        f.write(f"ncols {cols}\nnrows {rows}\nxllcorner {x0}\nyllcorner {y0}\ncellsize {cell}\n")
        for r in range(rows):
            y = y0 + (rows - r - 0.5) * cell
            f.write(" ".join(fmt % fn(x0 + (c + 0.5) * cell, y) for c in range(cols)) + "\n")


def run(*args):
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL)


def geotiff(tmp):
    # GeoTIFF: 10 m pixels, 10.4 km square about the origin (enough for a 10 km x 10 km
    # ENU extent, which UTM north meets 1.1 degrees off: terrain/valley-wide).
    asc = os.path.join(tmp, "valley.asc")
    write_asc(asc, X0 - 5200, Y0 - 5200, 10, 1040, 1040, lambda x, y: height(x - X0, y - Y0))
    out = os.path.join(HERE, "valley-utm.tif")
    run("gdal_translate", "-q", "-a_srs", "EPSG:32632", "-ot", "Float32", "-co", "COMPRESS=DEFLATE",
        "-co", "PREDICTOR=3", asc, out)
    remove_aux(HERE, "valley-utm.tif")


def tiles(tmp, folder):
    # The 1-degree tile: the same terrain at 90 m in UTM, warped to 3-arc-second geographic.
    coarse = os.path.join(tmp, "coarse.asc")
    write_asc(coarse, 330000, 5085000, 90, 1230, 1450, lambda x, y: height(x - X0, y - Y0), "%.1f")
    geo = os.path.join(tmp, "tile.tif")
    h = 1.5 / 3600.0  # half a pixel: DTED and SRTM samples sit on the whole degrees
    run("gdalwarp", "-q", "-s_srs", "EPSG:32632", "-t_srs", "EPSG:4326", "-r", "bilinear",
        "-te", str(7 - h), str(46 - h), str(8 + h), str(47 + h), "-ts", "1201", "1201", coarse, geo)
    os.makedirs(folder, exist_ok=True)
    # Written under temporary names and renamed, so a reader never sees half a tile.
    for name, driver in (("N46E007.dt1", "DTED"), ("N46E007.hgt", "SRTMHGT")):
        part = os.path.join(tmp, name)
        run("gdal_translate", "-q", "-ot", "Int16", "-of", driver, geo, part)
        os.replace(part, os.path.join(folder, name))
        remove_aux(folder, name)


def remove_aux(folder, name):
    aux = os.path.join(folder, name + ".aux.xml")
    if os.path.exists(aux):
        os.remove(aux)


def rotated_rect(cx, cy, length, width, angle):
    c, s = math.cos(angle), math.sin(angle)
    pts = []
    for lx, ly in ((-length / 2, -width / 2), (length / 2, -width / 2), (length / 2, width / 2),
                   (-length / 2, width / 2)):
        pts.append((cx + lx * c - ly * s, cy + lx * s + ly * c))
    return pts


def town():
    rng = random.Random(14)
    buildings, roads = [], []
    ident = 1
    for y in range(-1400, 1401, 32):
        a = math.atan2(1.0, 300.0 / 1500.0 * math.cos(y / 1500.0))  # along the valley
        ax, ay = math.cos(a), math.sin(a)
        nx, ny = -ay, ax  # across, to the west
        for side in (-1, 1):
            for row, offset in enumerate((24.0, 62.0)):
                if rng.random() < 0.12:
                    continue
                cx = axis(y) + side * offset * nx
                cy = y + side * offset * ny
                kind = rng.choice(["house", "house", "house", "residential", "industrial",
                                   "retail"])
                length, width = rng.uniform(11, 18), rng.uniform(8, 11)
                if kind == "industrial":
                    length, width = rng.uniform(20, 28), rng.uniform(12, 16)
                props = {"building": kind}
                shape = rng.random()
                if kind in ("house", "residential") and shape < 0.45:
                    props["roof:shape"] = "gabled"
                elif kind in ("house", "residential") and shape < 0.75:
                    props["roof:shape"] = "hipped"
                else:
                    props["roof:shape"] = "flat"
                if rng.random() < 0.5:
                    props["height"] = "%.1f" % rng.uniform(6, 12)
                elif rng.random() < 0.7:
                    props["building:levels"] = str(rng.randint(1, 4))
                rings = [rotated_rect(cx, cy, length, width, a)]
                if kind == "retail" and row == 1:  # an L-shaped shop: not convex
                    c, s = math.cos(a), math.sin(a)
                    lx, ly = length / 2, width / 2
                    local = [(-lx, -ly), (lx, -ly), (lx, ly + 8), (lx - 7, ly + 8), (lx - 7, ly),
                             (-lx, ly)]
                    rings = [[(cx + p * c - q * s, cy + p * s + q * c) for p, q in local]]
                    props["roof:shape"] = "flat"
                if kind == "industrial" and row == 1 and rng.random() < 0.5:  # a courtyard
                    rings.append(rotated_rect(cx, cy, length * 0.4, width * 0.4, a)[::-1])
                    props["roof:shape"] = "flat"
                buildings.append((ident, props, rings))
                ident += 1
    # Roads: the main road along the floor line, cross streets every 320 m.
    main = [(axis(y), float(y)) for y in range(-1500, 1501, 50)]
    roads.append((ident, {"highway": "primary", "name": "Valley Road"}, main))
    ident += 1
    for y in range(-1280, 1281, 320):
        a = math.atan2(1.0, 300.0 / 1500.0 * math.cos(y / 1500.0))
        nx, ny = -math.sin(a), math.cos(a)
        # Two streets, each from the main road's edge (5 m from its centre line) outward,
        # so that no two roads overlap (overlapping decals have no one right order).
        for side in (-1.0, 1.0):
            pts = [(axis(y) + side * t * nx, y + side * t * ny) for t in (5.0, 30.0, 90.0)]
            roads.append((ident, {"highway": "residential"}, pts))
            ident += 1
    return buildings, roads


def utm_to_wgs84(points):
    """(x, y) relative to (X0, Y0) -> (lon, lat) with gdaltransform (PROJ)."""
    text = "".join(f"{X0 + x:.3f} {Y0 + y:.3f}\n" for x, y in points)
    out = subprocess.run(["gdaltransform", "-s_srs", "EPSG:32632", "-t_srs", "EPSG:4326"],
                         input=text, capture_output=True, text=True, check=True).stdout.split("\n")
    return [(float(l.split()[0]), float(l.split()[1])) for l in out if l.strip()]


def vectors():
    buildings, roads = town()
    flat = [p for _, _, rings in buildings for ring in rings for p in ring]
    flat += [p for _, _, pts in roads for p in pts]
    geo = iter(utm_to_wgs84(flat))
    features, osm_nodes, osm_ways, osm_relations = [], [], [], []
    node_id = [1]

    def node(lonlat):
        osm_nodes.append((node_id[0], lonlat))
        node_id[0] += 1
        return node_id[0] - 1

    def rnd(p):
        return [round(p[0], 8), round(p[1], 8)]

    for ident, props, rings in buildings:
        grings = [[next(geo) for _ in ring] for ring in rings]
        coords = [[rnd(p) for p in r] + [rnd(r[0])] for r in grings]
        features.append({"type": "Feature", "id": ident, "properties": props,
                         "geometry": {"type": "Polygon", "coordinates": coords}})
        way_ids = []
        for r in grings:
            nodes = [node(p) for p in r]
            way_id = 100000 + len(osm_ways) + 1
            osm_ways.append((way_id, nodes + [nodes[0]], props if len(grings) == 1 else {}))
            way_ids.append(way_id)
        if len(grings) > 1:
            osm_relations.append((ident, way_ids, dict(props, type="multipolygon")))
    for ident, props, pts in roads:
        g = [next(geo) for _ in pts]
        features.append({"type": "Feature", "id": ident, "properties": props,
                         "geometry": {"type": "LineString", "coordinates": [rnd(p) for p in g]}})
        nodes = [node(p) for p in g]
        osm_ways.append((100000 + len(osm_ways) + 1, nodes, props))
    with open(os.path.join(HERE, "town.geojson"), "w") as f:
        json.dump({"type": "FeatureCollection", "name": "town", "features": features}, f,
                  separators=(",", ":"))
        f.write("\n")

    def tags(props):
        return "".join(f'    <tag k="{k}" v="{v}"/>\n' for k, v in props.items())

    with open(os.path.join(HERE, "town.osm"), "w") as f:
        f.write('<?xml version="1.0" encoding="UTF-8"?>\n<osm version="0.6" generator="generate.py">\n')
        for i, (lon, lat) in osm_nodes:
            f.write(f'  <node id="{i}" version="1" lat="{lat:.8f}" lon="{lon:.8f}"/>\n')
        for i, nodes, props in osm_ways:
            f.write(f'  <way id="{i}" version="1">\n')
            f.write("".join(f'    <nd ref="{n}"/>\n' for n in nodes) + tags(props) + "  </way>\n")
        for i, ways, props in osm_relations:
            f.write(f'  <relation id="{i}" version="1">\n')
            for k, w in enumerate(ways):
                role = "outer" if k == 0 else "inner"
                f.write(f'    <member type="way" ref="{w}" role="{role}"/>\n')
            f.write(tags(props) + "  </relation>\n")
        f.write("</osm>\n")
    write_pbf(os.path.join(HERE, "town.osm.pbf"), osm_nodes, osm_ways, osm_relations)


# OpenStreetMap PBF (https://wiki.openstreetmap.org/wiki/PBF_Format): protocol buffers
# written by hand, field numbers from the format's osmformat.proto and fileformat.proto.
def varint(n):
    out = bytearray()
    while True:
        b = n & 0x7F
        n >>= 7
        out.append(b | (0x80 if n else 0))
        if not n:
            return bytes(out)


def zigzag(n):
    return (n << 1) ^ (n >> 63)


def field_bytes(number, data):  # wire type 2: length-delimited
    return varint(number << 3 | 2) + varint(len(data)) + data


def field_varint(number, value):  # wire type 0
    return varint(number << 3) + varint(value)


def packed(number, values, signed=False):  # nothing for no values (readers reject it)
    if not values:
        return b""
    return field_bytes(number, b"".join(varint(zigzag(v) if signed else v) for v in values))


def deltas(values):
    return [v - p for v, p in zip(values, [0] + values[:-1])]


def blob(kind, message):
    body = field_varint(2, len(message)) + field_bytes(3, zlib.compress(message, 9))
    header = field_bytes(1, kind.encode()) + field_varint(3, len(body))
    return struct.pack(">I", len(header)) + header + body


def write_pbf(path, nodes, ways, relations):
    """Nodes (id, (lon, lat)), ways (id, node ids, tags), relations (id, way ids, tags; the
    first way outer, the rest inner) as one OSMHeader and one OSMData block. Coordinates
    at a granularity of 10 nanodegrees: the XML's eight decimals exactly."""
    strings = [""]
    index = {"": 0}

    def sid(text):
        if text not in index:
            index[text] = len(strings)
            strings.append(text)
        return index[text]

    granularity = 10
    ids = [i for i, _ in nodes]
    lats = [round(lat * 1e9 / granularity) for _, (lon, lat) in nodes]
    lons = [round(lon * 1e9 / granularity) for _, (lon, lat) in nodes]
    dense = (packed(1, deltas(ids), True) + packed(8, deltas(lats), True) +
             packed(9, deltas(lons), True))
    groups = [field_bytes(2, dense)]
    way_messages = b""
    for i, refs, props in ways:
        keys = [sid(k) for k in props]
        vals = [sid(str(v)) for v in props.values()]
        way_messages += field_bytes(3, field_varint(1, i) + packed(2, keys) + packed(3, vals) +
                                    packed(8, deltas(refs), True))
    groups.append(way_messages)
    rel_messages = b""
    for i, members, props in relations:
        keys = [sid(k) for k in props]
        vals = [sid(str(v)) for v in props.values()]
        roles = [sid("outer" if k == 0 else "inner") for k in range(len(members))]
        rel_messages += field_bytes(4, field_varint(1, i) + packed(2, keys) + packed(3, vals) +
                                    packed(8, roles) + packed(9, deltas(members), True) +
                                    packed(10, [1] * len(members)))
    groups.append(rel_messages)
    table = b"".join(field_bytes(1, s.encode()) for s in strings)
    block = field_bytes(1, table) + b"".join(field_bytes(2, g) for g in groups)
    block += field_varint(17, granularity)
    header = (field_bytes(4, b"OsmSchema-V0.6") + field_bytes(4, b"DenseNodes") +
              field_bytes(16, b"generate.py"))
    with open(path, "wb") as f:
        f.write(blob("OSMHeader", header) + blob("OSMData", block))


def write_gltf(path, primitives):
    """primitives: [(material name, [(x,y,z) ...], [(i,j,k) ...])], y up (glTF), metres."""
    blob, meshes, accessors, views, materials = b"", [], [], [], []
    for name, verts, tris in primitives:
        pos = b"".join(struct.pack("<3f", *v) for v in verts)
        idx = b"".join(struct.pack("<3H", *t) for t in tris)
        for data, target in ((pos, 34962), (idx, 34963)):
            views.append({"buffer": 0, "byteOffset": len(blob), "byteLength": len(data),
                          "target": target})
            blob += data + b"\0" * ((4 - len(data) % 4) % 4)
        lo = [min(v[k] for v in verts) for k in range(3)]
        hi = [max(v[k] for v in verts) for k in range(3)]
        accessors.append({"bufferView": len(views) - 2, "componentType": 5126,
                          "count": len(verts), "type": "VEC3", "min": lo, "max": hi})
        accessors.append({"bufferView": len(views) - 1, "componentType": 5123,
                          "count": 3 * len(tris), "type": "SCALAR"})
        materials.append({"name": name})
        meshes.append({"attributes": {"POSITION": len(accessors) - 2},
                       "indices": len(accessors) - 1, "material": len(materials) - 1})
    doc = {"asset": {"version": "2.0", "generator": "aeoss terrain/valley-town/generate.py"},
           "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
           "meshes": [{"primitives": meshes}], "materials": materials,
           "buffers": [{"byteLength": len(blob), "uri": "data:application/octet-stream;base64," +
                        base64.b64encode(blob).decode()}],
           "bufferViews": views, "accessors": accessors}
    with open(path, "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")


def quad(a, b, c, d):
    return [(a, b, c), (a, c, d)]


def hangar():
    """A U-shaped hangar, 40 m x 30 m, walls 8 m, flat roof: x east-ish, z north (glTF: y up).

    Plan (x, z): the U's opening faces +z; arms 10 m wide. Vertices of the outline, CCW seen
    from above (+y), with glTF's right-handed frame: x right, y up, z toward the viewer."""
    outline = [(-20, 15), (-20, -15), (20, -15), (20, 15), (10, 15), (10, -5), (-10, -5), (-10, 15)]
    # Seen from above (looking down -y), x right and -z up: CCW in (x, -z).
    n = len(outline)
    verts = [(x, 0.0, z) for x, z in outline] + [(x, 8.0, z) for x, z in outline]
    walls, roof = [], []
    for i in range(n):
        j = (i + 1) % n
        walls += quad(j, i, n + i, n + j)  # the outline runs clockwise seen from above
    # Roof and floor: the U as three convex quads (left arm, base, right arm).
    parts = [[0, 1, 6, 7], [1, 2, 5, 6], [2, 3, 4, 5]]
    for p in parts:
        roof += quad(*[n + k for k in reversed(p)])
        walls += quad(*p)
    return [("walls", verts, walls), ("roof", verts, roof)]


def orient(verts, tris):
    """Winds every triangle outward for a solid convex about its centroid."""
    c = [sum(v[k] for v in verts) / len(verts) for k in range(3)]
    out = []
    for t in tris:
        a, b, d = (verts[i] for i in t)
        u = [b[k] - a[k] for k in range(3)]
        w = [d[k] - a[k] for k in range(3)]
        nrm = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]]
        out.append(t if sum(nrm[k] * (a[k] - c[k]) for k in range(3)) > 0 else (t[0], t[2], t[1]))
    return out


def tower():
    n, r, top = 8, 4.0, 22.0
    verts = [(r * math.cos(2 * math.pi * k / n), 0.0, r * math.sin(2 * math.pi * k / n))
             for k in range(n)]
    verts += [(x * 1.3, top, z * 1.3) for x, _, z in verts]
    sides = [t for k in range(n) for t in quad(k, (k + 1) % n, n + (k + 1) % n, n + k)]
    bottom = [(0, k, k + 1) for k in range(1, n - 1)]
    cap = [(n, n + k, n + k + 1) for k in range(1, n - 1)]
    return [("walls", verts, orient(verts, sides + bottom)), ("roof", verts, orient(verts, cap))]


def tank_obj():
    n, r, h = 16, 9.0, 11.0
    verts = [(r * math.cos(2 * math.pi * k / n), 0.0, r * math.sin(2 * math.pi * k / n))
             for k in range(n)]
    verts += [(x, h, z) for x, _, z in verts] + [(0.0, h + 2.5, 0.0)]
    sides = orient(verts, [t for k in range(n) for t in quad(k, (k + 1) % n, n + (k + 1) % n, n + k)]
                   + [(0, k, k + 1) for k in range(1, n - 1)])
    roof = orient(verts, [(n + k, n + (k + 1) % n, 2 * n) for k in range(n)])
    with open(os.path.join(HERE, "tank.mtl"), "w") as f:
        f.write("# materials of tank.obj (aeoss terrain/valley-town/generate.py)\n")
        f.write("newmtl shell\nKd 0.8 0.8 0.8\nnewmtl roof\nKd 0.6 0.6 0.6\n")
    with open(os.path.join(HERE, "tank.obj"), "w") as f:
        f.write("# a storage tank, metres, y up (aeoss terrain/valley-town/generate.py)\n")
        f.write("mtllib tank.mtl\no tank\n")
        for v in verts:
            f.write("v %.4f %.4f %.4f\n" % v)
        for name, tris in (("shell", sides), ("roof", roof)):
            f.write(f"usemtl {name}\n")
            for t in tris:
                f.write("f %d %d %d\n" % tuple(i + 1 for i in t))


def main():
    if len(sys.argv) == 3 and sys.argv[1] == "--tiles":
        with tempfile.TemporaryDirectory(dir=os.path.dirname(os.path.abspath(sys.argv[2]))) as tmp:
            tiles(tmp, sys.argv[2])
        return
    if len(sys.argv) != 1:
        sys.exit("usage: generate.py [--tiles DIR]")
    with tempfile.TemporaryDirectory() as tmp:
        geotiff(tmp)
    vectors()
    write_gltf(os.path.join(HERE, "hangar.gltf"), hangar())
    write_gltf(os.path.join(HERE, "tower.gltf"), tower())
    tank_obj()


if __name__ == "__main__":
    main()
