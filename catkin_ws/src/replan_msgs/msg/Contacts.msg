Header header
Contact[] contacts
uint64 total_events            # robot-obstacle contact events since start
