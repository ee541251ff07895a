# Psi^N: the current planned footstep sequence, first entry the current support foot.
Header header
uint32 plan_id
int32 first_uncommitted        # index of the first step that replanning may still change
Footstep[] steps
