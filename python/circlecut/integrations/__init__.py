"""circlecut inside other libraries' data: ``shapely`` (Shapely 2 geometries, GeoPandas GeoSeries
and GeoDataFrames; optional extra ``circlecut[geo]``). Each module imports its library only when used."""
