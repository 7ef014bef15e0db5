begin Pieces
Part1 item_profile_200 1;0;0;0&0;1;0;0&0;0;1;0&0;0;0;1
Part2 item_profile_200 0;-1;0;80&1;0;0;120&0;0;1;0&0;0;0;1
Part3 item_angle_bracket 0;-1;0;60&1;0;0;20&0;0;1;0&0;0;0;1
end Pieces
