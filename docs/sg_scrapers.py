"""A sphinx-gallery image scraper for GIF files written by a gallery example.

An example that writes a GIF (for instance with :func:`problems.animate`) and keeps its path in
a global variable (a :class:`pathlib.Path` ending in ``.gif``) gets that GIF shown below the code
cell that wrote it: the scraper copies the file into the gallery's image folder and emits the
image directive. Used through ``image_scrapers = ("matplotlib", "sg_scrapers")`` in ``conf.py``
(sphinx-gallery calls :func:`_get_sg_image_scraper`).
"""

from __future__ import annotations

import shutil
from pathlib import Path
from typing import Any

from sphinx_gallery.scrapers import figure_rst


def gif_scraper(block: Any, block_vars: dict[str, Any], gallery_conf: dict[str, Any]) -> str:
    """Copy GIFs newly referenced by the example's globals into the gallery images."""
    seen: set[tuple[str, float]] = block_vars.setdefault("_gif_scraper_seen", set())
    found = []
    for value in list(block_vars.get("example_globals", {}).values()):
        if isinstance(value, Path) and value.suffix.lower() == ".gif" and value.is_file():
            key = (str(value.resolve()), value.stat().st_mtime)
            if key not in seen:
                seen.add(key)
                found.append(value)
    images = []
    iterator = block_vars["image_path_iterator"]
    for gif in found:
        target = Path(iterator.next()).with_suffix(".gif")
        shutil.copyfile(gif, target)
        images.append(target)
    if not images:
        return ""
    return figure_rst(images, gallery_conf["src_dir"])


def _get_sg_image_scraper():
    """Entry point used by sphinx-gallery for the string ``"sg_scrapers"``."""
    return gif_scraper
