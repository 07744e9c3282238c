"""Registers the Processing provider when QGIS starts Processing (also under qgis_process)."""

from qgis.core import QgsApplication


class CirclecutPlugin:
    def __init__(self, iface):
        self.iface = iface
        self.provider = None

    def initProcessing(self):
        from .provider import CirclecutProvider

        self.provider = CirclecutProvider()
        QgsApplication.processingRegistry().addProvider(self.provider)

    def initGui(self):
        self.initProcessing()

    def unload(self):
        if self.provider is not None:
            QgsApplication.processingRegistry().removeProvider(self.provider)
