"""The installed version of cs-hero (recorded in every sweep's header and shown by
``cshero --version``); ``0+unknown`` in a checkout that was never installed."""

from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("cs-hero")
except PackageNotFoundError:  # running from a checkout that was never installed
    __version__ = "0+unknown"
