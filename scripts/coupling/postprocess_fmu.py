"""Declare the output dependencies of a pythonfmu-built FMU.

pythonfmu 0.7 lists the outputs in <ModelStructure> without `dependencies`,
which tells an importer "depends on every input" (FMI 2.0, 2.2.8). For the
coupling FMUs we know better and a master that sorts by dependencies needs it:
ServoMotors and HelixReference outputs are states (no feedthrough); a
PidControllers output u[i] depends on q_ref[i], q[i], w[i] only, e[i] on
q_ref[i], q[i].

Usage: python postprocess_fmu.py FMU  (rewrites modelDescription.xml in place)
"""
import os
import re
import shutil
import sys
import tempfile
import xml.etree.ElementTree as ET
import zipfile


def dependencies(model_name, outputs, index_of):
    """Map output name -> list of input indices (1-based)."""
    deps = {}
    for name in outputs:
        if model_name == "PidControllers":
            k = re.search(r"\[(\d+)\]", name).group(1)
            deps[name] = [index_of[f"q_ref[{k}]"], index_of[f"q[{k}]"]] + (
                [index_of[f"w[{k}]"]] if name.startswith("u") else [])
        else:
            deps[name] = []
    return deps


def main(path):
    with zipfile.ZipFile(path) as z:
        items = {n: z.read(n) for n in z.namelist()}
    root = ET.fromstring(items["modelDescription.xml"])
    model_name = root.get("modelName")
    svs = root.find("ModelVariables").findall("ScalarVariable")
    index_of = {sv.get("name"): i + 1 for i, sv in enumerate(svs)}
    outputs = [sv.get("name") for sv in svs if sv.get("causality") == "output"]
    deps = dependencies(model_name, outputs, index_of)
    ms = root.find("ModelStructure")
    for child in list(ms):
        ms.remove(child)
    outs = ET.SubElement(ms, "Outputs")
    init = ET.SubElement(ms, "InitialUnknowns")
    for name in outputs:
        attrs = {"index": str(index_of[name]), "dependencies": " ".join(map(str, deps[name]))}
        ET.SubElement(outs, "Unknown", attrs)
        ET.SubElement(init, "Unknown", {"index": str(index_of[name])})
    ET.indent(root)
    items["modelDescription.xml"] = b'<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="utf-8")
    tmp = tempfile.NamedTemporaryFile(delete=False, suffix=".fmu")
    tmp.close()
    with zipfile.ZipFile(tmp.name, "w", zipfile.ZIP_DEFLATED) as z:
        for n, data in items.items():
            z.writestr(n, data)
    shutil.move(tmp.name, path)
    os.chmod(path, 0o644)


if __name__ == "__main__":
    for p in sys.argv[1:]:
        main(p)
