# Starts the controller clock (k = 0), or asks it to finish the current step and come to rest.
uint8 START=0
uint8 STOP=1

Header header
uint8 command
