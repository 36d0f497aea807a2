% inertia.lp -- the rigid-body inertia of every segment, about its reference frame's origin, in its axes.
%
% A body's inertia is given about its centre of mass (a point of the body) with axes of some frame of
% the body, and the centre of mass as a position w.r.t. some frame's origin. All of these are constant
% in the segment, so the generator folds them into one constant per segment (summing bodies that
% fixed joints merge into one segment).

% body_inertia(B, IC, SeenBy, YC, Wrt, PosSeenBy): coordinate IC of B's inertia about its COM, with
% axes of frame SeenBy; YC gives the COM w.r.t. the origin of frame Wrt, with axes of frame PosSeenBy.
body_inertia(B, IC, S, YC, W, PS) :- inertia(I, Pc), inertia_coord(IC, I, S), simplex(B, Pc), body(B),
                                     position(Y, Pc, O), position_coord(YC, Y, PS), frame_origin(W, O).

% segment_inertia(R, B, IC, S, YC, W, PS): body B contributes to the inertia of segment R.
segment_inertia(R, B, IC, S, YC, W, PS) :- body_inertia(B, IC, S, YC, W, PS), body_segment(B, R),
                                           seg(S, R), seg(W, R), seg(PS, R).

var(inertia(R), rigid_body_inertia, 13) :- segment_ref(R).
constant(inertia(R), segment_inertia) :- segment_ref(R).

has_inertia(B) :- body_inertia(B, _, _, _, _, _).
has_com(Pc) :- position(_, Pc, _).
error(inertia_without_com, I, Pc) :- inertia(I, Pc), not has_com(Pc).
error(inertia_frames_outside_body, B, IC) :- body_inertia(B, IC, S, YC, W, PS), body_segment(B, R),
                                             not seg(S, R).
