uint8 LEFT=0
uint8 RIGHT=1

uint8 side
float64 x                      # sole centre on the floor, map frame (m)
float64 y
float64 yaw                    # rad
float64 apex_height            # swing apex height of the step that lands here (m)
