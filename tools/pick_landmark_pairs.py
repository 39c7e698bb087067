#!/usr/bin/python3
"""How examples/pairs/*.json were picked (issue 11): geometric rules on each mesh's own frame, checked by eye.

    /usr/bin/python3 tools/pick_landmark_pairs.py [--meshes .cache/meshes] [--out examples/pairs]
    /usr/bin/python3 tools/pick_landmark_pairs.py --tips MESH.off [K]   # K farthest-point tips, to start a new mesh

Each mesh gets an up and a forward direction (read off renders of its axis views) and the vertex indices of its
limb tips (from --tips: geodesic farthest-point sampling finds feet, hands, tail, horns and ears first). The rules
then name the landmarks: feet front/hind by forward, left/right by left = up x forward (the creature's own left,
so left hoof <-> left foot); back and belly on the midline halfway between the feet; snout the most forward
midline point (of the head, for bipeds); top of the head the highest midline point near the snout. A biped's hands
pair with a quadruped's front feet and its feet with the hind feet; its back/belly are at half height (a biped as
a quadruped reared up). Check every set with tools/landmark_sheet.py before using it.
"""

import argparse
import heapq
import json
import os

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
D = os.path.join(ROOT, ".cache/meshes")


def read_off(path):
    rows = [line.split("#")[0].split() for line in open(path)]
    rows = [r for r in rows if r]
    if rows[0][0].upper().endswith("OFF"):
        rows = ([rows[0][1:]] if len(rows[0]) > 1 else []) + rows[1:]
    nv, nf = int(rows[0][0]), int(rows[0][1])
    V = np.array([[float(x) for x in r[:3]] for r in rows[1:1 + nv]])
    F = [[int(x) for x in r[1:1 + int(r[0])]] for r in rows[1 + nv:1 + nv + nf]]
    return V, F


def tips(path, k):
    """k vertices by geodesic farthest-point sampling (edge-graph Dijkstra), starting from the farthest from 0."""
    V, F = read_off(path)
    adj = [[] for _ in V]
    for f in F:
        for a, b in ((f[0], f[1]), (f[1], f[2]), (f[2], f[0])):
            w = float(np.linalg.norm(V[a] - V[b]))
            adj[a].append((b, w))
            adj[b].append((a, w))

    def dijkstra(sources, d):
        h = [(0.0, s) for s in sources]
        for s in sources:
            d[s] = 0.0
        while h:
            du, u = heapq.heappop(h)
            if du > d[u]:
                continue
            for v, w in adj[u]:
                if du + w < d[v]:
                    d[v] = du + w
                    heapq.heappush(h, (du + w, v))
        return d

    d = dijkstra([0], np.full(len(V), np.inf))
    picks = [int(d.argmax())]
    d = dijkstra(picks, np.full(len(V), np.inf))
    while len(picks) < k:
        picks.append(int(d.argmax()))
        d = dijkstra([picks[-1]], d)
    return picks


# Per mesh: up and forward in its own coordinates, the kind, and tip indices by role (unordered left/right).
# The bull charges with its head turned and lowered: its muzzle and poll (the vertex nearest the midpoint of the
# horn tips) are given, the rules put them on the neck and the shoulder hump.
# per mesh: up, forward (mesh axes), and FPS tip indices by role (unordered where left/right)
C={
 'cow': dict(up=(0,1,0), fw=(1,0,0), kind='quad', feet=[911,2265,779,2133], snout=1156, tail=2352),
 'triceratops': dict(up=(0,1,0), fw=(1,0,0), kind='quad', snout_below=0.1, feet=[1580,884,1720,1028], snout=None, tail=2149, horns=[411,2320]),
 'bull': dict(up=(0,1,0), fw=(-1,0,0), kind='quad', frame_from_feet=[37,1,201,114], snout_above=0.0, feet=[37,201,1,114], snout=3541, head_top=5367, tail=6193, horns=[5926,5929]),
 'bear': dict(up=(0,1,0), fw=(0,0,1), kind='biped', feet=[4116,9726], hands=[8409,4292], snout=794, tail=13749, horns=[8768,7906]),
 'camel': dict(up=(0,1,0), fw=(0,0,1), kind='quad', feet=[8801,9212,9008,9494], snout=None, tail=512),
 'dino': dict(up=(0,0,1), fw=(0,-1,0), kind='biped', feet=[3359,3684], hands=[3612,3619], snout=None, tail=1776),
 'diplodocus': dict(up=(0,1,0), fw=(1,0,0), kind='quad', feet=[3147,10224,21881,22382], snout=4012, head_turned=True, tail=15655),
 'man': dict(up=(0,0,1), fw=None, kind='biped', feet=[16999,14544], hands=[8645,11989], snout=None, tail=None),
 'armadillo': dict(up=(0,1,0), fw=(0,0,-1), kind='biped', midline_bbox=True, feet=[16958,15759], hands=[1,969], snout=428, tail=17276, horns=[4875,5867]),
 'homer': dict(up=(0,1,0), fw=(0,0,1), kind='biped', feet=[1574,3633], hands=[135,13], snout=None, tail=None),
}
HEADS={
 'lion-head': dict(up=(0,0.7071,0.7071), fw=(0,-0.7071,0.7071), chin_depth=0.12),
 'mannequin-devil': dict(up=(0,0,1), fw=(0,-1,0)),
}
def head_landmarks(m):
    c=HEADS[m]; V,F=read_off(os.path.join(D, m + '.off')); ctr=(V.min(0)+V.max(0))/2; s=np.linalg.norm(V.max(0)-V.min(0))/2
    P=(V-ctr)/s; up=np.array(c['up'],float); fw=np.array(c['fw'],float); left=np.cross(up,fw)
    U,Fw,L=P@up,P@fw,P@left
    mid=abs(L)<0.03
    def best(mask,score): w=np.where(mask)[0]; return int(w[score[w].argmax()])
    out={}
    nose=best(mid,Fw); top=best(mid,U)
    out['nose tip']=nose; out['top of the head']=top
    out['forehead (midline, between nose and top of the head)']=best(mid&(abs(U-(U[nose]+U[top])/2)<0.03),Fw)
    out['back of the head']=best(mid&(abs(U-U[nose])<0.05),-Fw)
    out['chin']=best(mid&(U<U[nose]-0.1)&(Fw>Fw[nose]-c.get('chin_depth',0.25)),-U)
    above=U>U[nose]
    out['left side of the head (ear)']=best(above,L); out['right side of the head (ear)']=best(above,-L)
    return out
def landmarks(m, fwsign=None):
    if m in HEADS: return head_landmarks(m)
    c=C[m]; V,F=read_off(os.path.join(D, m + '.off')); ctr=(V.min(0)+V.max(0))/2; s=np.linalg.norm(V.max(0)-V.min(0))/2
    P=(V-ctr)/s; up=np.array(c['up'],float); fw=np.array(c['fw'] if c['fw'] else fwsign,float)
    if c.get('frame_from_feet'):
        # a tilted quadruped: forward from hind to front feet, up normal to the feet's plane
        fl,fr,hl,hr=[P[i] for i in c['frame_from_feet']]
        fw=(fl+fr-hl-hr); fw/=np.linalg.norm(fw); side=(fl-fr+hl-hr); up=np.cross(side,fw)
        up-=fw*(up@fw); up/=np.linalg.norm(up)
        if (P[c['feet']]@up).mean()>0: up=-up
    left=np.cross(up,fw)
    U,Fw,L=P@up,P@fw,P@left
    if not c.get('midline_bbox'):
        L=L-L[c['feet']].mean()  # the midline between the feet, not the bounding box's (armadillo: a foot is turned in)
    out={}
    def lr(idx,a,b):
        i,j=sorted(idx,key=lambda k:-L[k]); out[a]=i; out[b]=j
    if c['kind']=='quad':
        fr=sorted(c['feet'],key=lambda k:-Fw[k])
        lr(fr[:2],'front left foot','front right foot'); lr(fr[2:],'hind left foot','hind right foot')
        mid=np.mean(Fw[c['feet']])
        band=(abs(Fw-mid)<0.04)&(abs(L)<0.04)
        out['back (middle of the top)']=int(np.where(band)[0][U[band].argmax()])
        out['belly (middle of the underside)']=int(np.where(band)[0][U[band].argmin()])
    else:
        lr(c['hands'],'front left foot','front right foot'); lr(c['feet'],'hind left foot','hind right foot')
        lo=np.mean(U[c['feet']]); hi=U.max(); h=lo+0.5*(hi-lo)
        band=(abs(U-h)<0.03)&(abs(L)<0.04)
        out['back (middle of the top)']=int(np.where(band)[0][Fw[band].argmin()])
        out['belly (middle of the underside)']=int(np.where(band)[0][Fw[band].argmax()])
    sn=c['snout'] if c['snout'] is not None else None
    if sn is None:
        if c['kind']=='quad':
            front=(abs(L)<0.05)&(U<c.get('snout_below',9))&(U>c.get('snout_above',-9)); sn=int(np.where(front)[0][Fw[front].argmax()])
        else:
            head=(U>U.max()-0.25)&(abs(L)<0.1); sn=int(np.where(head)[0][Fw[head].argmax()])
    out['snout / nose tip']=sn
    # a head turned to one side (diplodocus): its own midline through the snout, not the body's
    near=(np.linalg.norm(P-P[sn],axis=1)<(0.15 if c.get('head_turned') else 0.3))&(abs(L-(L[sn] if c.get('head_turned') else 0))<0.02)
    out['top of the head']=c.get('head_top') or int(np.where(near)[0][U[near].argmax()])
    if c.get('tail') is not None: out['tail tip']=c['tail']
    if c.get('horns'): lr(c['horns'],'left horn / ear','right horn / ear')
    return out


MAN_FORWARD = (0, -1, 0)
PAIRS = [("cow", "triceratops"), ("bull", "bear"), ("camel", "dino"), ("diplodocus", "camel"),
         ("triceratops", "diplodocus"), ("homer", "cow"), ("man", "bull"), ("man", "armadillo"), ("homer", "man"),
         ("armadillo", "dino"), ("lion-head", "mannequin-devil")]


def write(a, b, out_dir):
    la = landmarks(a, MAN_FORWARD if a == "man" else None)
    lb = landmarks(b, MAN_FORWARD if b == "man" else None)
    pairs = [dict(source=int(la[k]), target=int(lb[k]), name=k) for k in la if k in lb]
    with open(os.path.join(out_dir, f"{a}_{b}.json"), "w") as f:
        json.dump(dict(source=a + ".off", target=b + ".off", pairs=pairs), f, indent=1)
    print(a, b, len(pairs))


def main():
    global D
    ap = argparse.ArgumentParser()
    ap.add_argument("--meshes", default=D)
    ap.add_argument("--out", default=os.path.join(ROOT, "examples/pairs"))
    ap.add_argument("--tips", nargs="+", metavar=("MESH", "K"))
    args = ap.parse_args()
    if args.tips:
        print(",".join(map(str, tips(args.tips[0], int(args.tips[1]) if len(args.tips) > 1 else 16))))
        return
    D = args.meshes
    for a, b in PAIRS:
        write(a, b, args.out)


if __name__ == "__main__":
    main()
