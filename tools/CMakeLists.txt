# Engineer tools arrive below.
