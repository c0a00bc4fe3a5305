#!/usr/bin/env python3
"""Writes the seed corpora of tests/fuzz/corpus/<target>/ from the shipped files
(terrain/, flightpaths/, tests/app/bad_inputs/base/) and from every case of the bad-input
catalog (its edited copy of base/), renaming the files a scene or flight path names to
the companions of tests/fuzz/data/. Seeds over 64 KiB are left out. Run from anywhere;
rewrites corpus/ (regressions/ is kept by hand)."""
import glob
import hashlib
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.normpath(os.path.join(here, "..", ".."))
sys.path.insert(0, os.path.join(root, "tests", "app", "bad_inputs"))
import run_catalog  # noqa: E402

corpus = os.path.join(here, "corpus")
seeds = {}


def add(target, data):
    if isinstance(data, str):
        data = data.encode("utf-8", "surrogateescape")
    if len(data) > 65536:
        return
    seeds.setdefault(target, {})[hashlib.sha1(data).hexdigest()[:16]] = data


def read(path):
    with open(path, "rb") as f:
        return f.read()


def scene_names(text):
    text = re.sub(r'grid\s*=\s*"[^"]*"', 'grid = "ground.asc"', text)
    text = re.sub(r'classes\s*=\s*"[^"]*"', 'classes = "classes.asc"', text)
    text = re.sub(r'dem\s*=\s*"[^"]*"', 'dem = "small.tif"', text)
    text = re.sub(r'source\s*=\s*"[^"]*"', 'source = "fp.geojson"', text)
    return text


def flight_names(text):
    text = re.sub(r'file\s*=\s*"[^"]*\.csv"', 'file = "log.csv"', text)
    return re.sub(r'file\s*=\s*"[^"]*\.kml"', 'file = "log.kml"', text)


def add_case_folder(folder):
    for name in os.listdir(folder):
        data = read(os.path.join(folder, name))
        text = data.decode("utf-8", "surrogateescape")
        if name.startswith("scene"):
            add("scene", scene_names(text))
        elif name.endswith(".toml"):
            add("flight_path", flight_names(text))
        elif name.endswith(".asc"):
            add("grid", data)
        elif name.endswith(".csv"):
            add("csv_track", data)
        elif name.endswith(".kml"):
            add("kml_track", data)


# Shipped files.
for f in glob.glob(os.path.join(root, "terrain", "*", "scene.toml")):
    add("scene", scene_names(read(f).decode()))
for f in glob.glob(os.path.join(root, "terrain", "*", "*.asc")):
    add("grid", read(f))
for f in glob.glob(os.path.join(root, "flightpaths", "*.toml")):
    add("flight_path", flight_names(read(f).decode()))
for f in glob.glob(os.path.join(root, "flightpaths", "logs", "*.csv")):
    add("csv_track", read(f))
for f in glob.glob(os.path.join(root, "flightpaths", "logs", "*.kml")):
    add("kml_track", read(f))
add_case_folder(os.path.join(root, "tests", "app", "bad_inputs", "base"))
data = os.path.join(here, "data")
for name in ("tank.obj", "hangar.gltf", "tower.gltf"):
    add("mesh", read(os.path.join(data, name)))
add("dem", read(os.path.join(data, "small.tif")))
add("footprints", read(os.path.join(data, "fp.geojson")))
add("footprints", read(os.path.join(data, "fp.osm")))
add("footprints", read(os.path.join(root, "terrain", "valley-town", "town.osm.pbf")))
add("footprints", read(os.path.join(root, "tests", "cases", "hipped-footprints", "houses.geojson")))

# Small rasters of the same ground in the other forms the DEM target writes.
with tempfile.TemporaryDirectory() as tmp:
    vrt = os.path.join(tmp, "dem.vrt")
    subprocess.run(["gdal_translate", "-q", "-of", "VRT", os.path.join(data, "small.tif"), vrt], check=True)
    add("dem", re.sub(r'<SourceFilename relativeToVRT="[01]">[^<]*</SourceFilename>',
                      '<SourceFilename relativeToVRT="1">small.tif</SourceFilename>', read(vrt).decode()))
    asc = os.path.join(tmp, "dem.asc")
    subprocess.run(["gdal_translate", "-q", "-of", "AAIGrid", "-outsize", "20", "20",
                    os.path.join(data, "small.tif"), asc], check=True)
    add("dem", read(asc))
    for co in (["COMPRESS=DEFLATE"], ["COMPRESS=LZW", "PREDICTOR=2"], ["TILED=YES", "BLOCKXSIZE=16", "BLOCKYSIZE=16"]):
        tif = os.path.join(tmp, "v.tif")
        args = ["gdal_translate", "-q", "-outsize", "24", "24"]
        for c in co:
            args += ["-co", c]
        subprocess.run(args + [os.path.join(data, "small.tif"), tif], check=True)
        add("dem", read(tif))

# Every case of the bad-input catalog.
catalog = os.path.join(root, "tests", "app", "bad_inputs", "catalog.txt")
with tempfile.TemporaryDirectory() as tmp:
    for i, line in enumerate(open(catalog, encoding="utf-8").read().splitlines()):
        if not line.strip() or line.startswith("#"):
            continue
        name, _, edits, _, _ = run_catalog.split_fields(line)
        case = os.path.join(tmp, str(i))
        shutil.copytree(os.path.join(root, "tests", "app", "bad_inputs", "base"), case)
        run_catalog.apply_edits(case, name, edits)
        add_case_folder(case)

shutil.rmtree(corpus, ignore_errors=True)
for target, files in sorted(seeds.items()):
    os.makedirs(os.path.join(corpus, target))
    for digest, data in sorted(files.items()):
        with open(os.path.join(corpus, target, digest), "wb") as f:
            f.write(data)
    print(f"{target}: {len(files)} seeds")
