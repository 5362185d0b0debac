# The bench arrives with issue 6.
