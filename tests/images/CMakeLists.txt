# Image tests of the renderer: filled in below.
