Header header
FloorZone[] zones
