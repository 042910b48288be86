"""Where the project's shipped files live (models, scenarios)."""

from __future__ import annotations

from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parents[1]
MODELS_DIR = REPO_ROOT / "models"
HERO_DIR = MODELS_DIR / "hero"
OBJECTS_DIR = MODELS_DIR / "objects"
SCENARIOS_DIR = REPO_ROOT / "scenarios"
