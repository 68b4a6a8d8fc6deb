"""Where the project's bundled assets live and where outputs go by default.

The robot model and the bundled worlds are package data inside ``mjsearch/``, so an
installed wheel finds them as a source checkout does. Outputs go under the current
working directory (``./logs/``), never inside the package.
"""

from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent
MODELS_DIR = PACKAGE_DIR / "models"
WORLDS_DIR = PACKAGE_DIR / "worlds"
P3DX_XML = MODELS_DIR / "p3dx" / "p3dx.xml"


def logs_dir() -> Path:
    """Default output folder: ``logs/`` under the current working directory."""
    return Path.cwd() / "logs"
