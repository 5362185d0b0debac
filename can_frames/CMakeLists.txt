# The CAN layer arrives with issue 3.
