"""The networks of c3reg's depth stage, after pix2pix (Isola et al., CVPR 2017), the conditional GAN the C3VD
paper trained to turn colonoscopy frames into depth: a U-Net generator and a PatchGAN discriminator, narrowed so
that they train on two CPU cores. Every layer is one that OpenCV DNN (Debian 12's 4.6) runs from ONNX."""
import torch
import torch.nn as nn


def down(cin, cout, norm=True):
    layers = [nn.Conv2d(cin, cout, 4, stride=2, padding=1, bias=not norm)]
    if norm:
        layers.append(nn.BatchNorm2d(cout))
    layers.append(nn.LeakyReLU(0.2, inplace=True))
    return nn.Sequential(*layers)


def up(cin, cout, dropout=False):
    layers = [nn.ConvTranspose2d(cin, cout, 4, stride=2, padding=1, bias=False), nn.BatchNorm2d(cout),
              nn.ReLU(inplace=True)]
    if dropout:
        layers.append(nn.Dropout(0.5))
    return nn.Sequential(*layers)


class UNetGenerator(nn.Module):
    """RGB in [0, 1] (N x 3 x H x W, H and W multiples of 32) to depth / max_depth in (0, 1) (N x 1 x H x W).

    Five halvings take 256 x 320 to 8 x 10, so the innermost features see the whole lumen; the skips carry the
    folds' edges back at full resolution, which is what the registration's Canny edges are taken from."""

    def __init__(self, width=24):
        super().__init__()
        w = width
        self.d1 = down(3, w, norm=False)    # 1/2
        self.d2 = down(w, 2 * w)            # 1/4
        self.d3 = down(2 * w, 4 * w)        # 1/8
        self.d4 = down(4 * w, 8 * w)        # 1/16
        self.d5 = down(8 * w, 8 * w)        # 1/32
        self.u5 = up(8 * w, 8 * w, dropout=True)
        self.u4 = up(16 * w, 4 * w)
        self.u3 = up(8 * w, 2 * w)
        self.u2 = up(4 * w, w)
        self.out = nn.Sequential(nn.ConvTranspose2d(2 * w, 1, 4, stride=2, padding=1), nn.Sigmoid())

    def forward(self, x):
        e1 = self.d1(x)
        e2 = self.d2(e1)
        e3 = self.d3(e2)
        e4 = self.d4(e3)
        e5 = self.d5(e4)
        y = self.u5(e5)
        y = self.u4(torch.cat([y, e4], 1))
        y = self.u3(torch.cat([y, e3], 1))
        y = self.u2(torch.cat([y, e2], 1))
        return self.out(torch.cat([y, e1], 1))


class PatchDiscriminator(nn.Module):
    """pix2pix's PatchGAN: scores overlapping patches (about 34 px across here) of (frame, depth) as real or made,
    which penalizes the blur an L1 loss alone leaves at depth edges."""

    def __init__(self, width=32):
        super().__init__()
        w = width
        self.net = nn.Sequential(down(4, w, norm=False), down(w, 2 * w), down(2 * w, 4 * w),
                                 nn.Conv2d(4 * w, 1, 4, stride=1, padding=1))

    def forward(self, rgb, depth_code):
        return self.net(torch.cat([rgb, depth_code], 1))
