# The desktop viewer: filled in below.
