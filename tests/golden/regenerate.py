"""Rewrite the golden MJCF files (run after an intended change to the generator)."""

from pathlib import Path

import mujoco

from secr_env.model import preset, to_xml

here = Path(__file__).parent
for variant in ("secr", "ccecr"):
    text = f"<!-- mujoco {mujoco.__version__} -->\n" + to_xml(preset(variant))
    (here / f"{variant}_scene.xml").write_text(text)
    print("wrote", here / f"{variant}_scene.xml")
