<?xml version="1.0"?>
<opencv_storage>
<image_width>320</image_width>
<image_height>240</image_height>
<camera_matrix type_id="opencv-matrix"><rows>3</rows><cols>3</cols><dt>d</dt>
<data>262.5 0. 159.5 0. 262.5 119.5 0. 0. 1.</data></camera_matrix>
</opencv_storage>
