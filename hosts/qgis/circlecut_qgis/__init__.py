"""The circlecut QGIS plugin: a Processing provider (id ``circlecut``). The circlecut package it runs
is the one the plugin carries in its ``ext`` folder (put there by ``make qgis-plugin``), else one
installed for QGIS's Python."""

import os
import sys

HERE = os.path.dirname(__file__)
CARRIED = os.path.join(HERE, "ext")
if os.path.isdir(CARRIED) and CARRIED not in sys.path:
    sys.path.insert(0, CARRIED)


def classFactory(iface):
    from .plugin import CirclecutPlugin

    return CirclecutPlugin(iface)
