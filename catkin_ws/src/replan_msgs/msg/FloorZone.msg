# A floor polygon that the feet must not touch ("artificial obstacle").
string id
geometry_msgs/Polygon polygon  # z ignored, counter-clockwise or clockwise
