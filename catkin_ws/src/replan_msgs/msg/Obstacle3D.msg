# One tracked rigid obstacle.
uint8 BOX=0
uint8 CYLINDER=1
uint8 SPHERE=2
uint8 MESH=3

string id
uint8 shape
float64[] size                 # BOX: x y z; CYLINDER: radius height; SPHERE: radius; MESH: unused
geometry_msgs/Pose pose        # centre of the shape, in the header's frame
string mesh_resource           # MESH only: file:// or package:// URI
float64 mesh_scale             # MESH only; 0 means 1
