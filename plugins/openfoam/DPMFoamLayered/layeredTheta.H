/*---------------------------------------------------------------------------*\
  =========                 |
  \\      /  F ield         | OpenFOAM: The Open Source CFD Toolbox
   \\    /   O peration     |
    \\  /    A nd           | www.openfoam.com
     \\/     M anipulation  |
-------------------------------------------------------------------------------
    Copyright (C) 2013-2016 OpenFOAM Foundation (DPMFoam, KinematicCloud::theta)
    Copyright (C) 2026 immersed granular avalanches project (layered theta)
-------------------------------------------------------------------------------
License
    This file is part of DPMFoamLayered, derived from OpenFOAM v1912's DPMFoam.

    OpenFOAM is free software: you can redistribute it and/or modify it
    under the terms of the GNU General Public License as published by
    the Free Software Foundation, either version 3 of the License, or
    (at your option) any later version.

    OpenFOAM is distributed in the hope that it will be useful, but WITHOUT
    ANY WARRANTY; without even the implied warranty of MERCHANTABILITY or
    FITNESS FOR A PARTICULAR PURPOSE.  See the GNU General Public License
    for more details.

    You should have received a copy of the GNU General Public License
    along with OpenFOAM.  If not, see <http://www.gnu.org/licenses/>.

Class
    Foam::layeredTheta

Description
    The particle volume fraction theta of a cloud averaged over horizontal
    layers of cells (planes normal to z), in place of KinematicCloud::theta()
    (each parcel's whole volume in the cell of its centre).

    The mesh must consist of layers: every cell spans exactly one interval
    [z_k, z_k+1] of the sorted set of the cells' z bounds (a blockMesh cuboid
    with any number of cells along x and y is one). Each parcel's volume
    nParticle pi d^3/6 is split between the layers it intersects by the exact
    volumes of its spherical slabs,

        V(z_a, z_b) = pi [r^2 h - h^3/3]_{h_a}^{h_b},  h = z - z_p clipped to [-r, r],

    the part below the lowest (above the highest) layer face counted in the
    lowest (highest) layer, so that every parcel's volume is counted exactly
    once. The layer sums are reduced over all processors and divided by the
    layer's total cell volume; every cell of a layer gets the layer's value.
    theta is then continuous in the parcel positions and the solid volume
    sum_cells theta V equals the cloud's volume to round-off.

SourceFiles
    layeredTheta.H (header only)

\*---------------------------------------------------------------------------*/

#ifndef layeredTheta_H
#define layeredTheta_H

#include "fvMesh.H"
#include "volFields.H"
#include "extrapolatedCalculatedFvPatchFields.H"
#include "SortableList.H"

namespace Foam
{

class layeredTheta
{
    const fvMesh& mesh_;

    //- z of the layer faces, ascending (nLayers + 1 values)
    scalarField faces_;

    //- layer of each cell of this processor
    labelList cellLayer_;

    //- total cell volume of each layer over all processors
    scalarField layerVolume_;


    //- the z bounds of every cell of this processor
    void cellBounds(scalarField& zlo, scalarField& zhi) const
    {
        const pointField& pts = mesh_.points();
        const labelListList& cp = mesh_.cellPoints();
        zlo.setSize(mesh_.nCells());
        zhi.setSize(mesh_.nCells());
        forAll(cp, celli)
        {
            scalar lo = GREAT, hi = -GREAT;
            for (const label pi : cp[celli])
            {
                lo = min(lo, pts[pi].z());
                hi = max(hi, pts[pi].z());
            }
            zlo[celli] = lo;
            zhi[celli] = hi;
        }
    }

    //- index of value z in faces_ (within tol), -1 if none
    label faceIndex(const scalar z, const scalar tol) const
    {
        label a = 0, b = faces_.size() - 1;
        while (b - a > 1)
        {
            const label m = (a + b)/2;
            if (faces_[m] <= z) { a = m; } else { b = m; }
        }
        if (mag(faces_[a] - z) <= tol) return a;
        if (mag(faces_[b] - z) <= tol) return b;
        return -1;
    }


public:

    explicit layeredTheta(const fvMesh& mesh)
    :
        mesh_(mesh)
    {
        scalarField zlo, zhi;
        cellBounds(zlo, zhi);

        const boundBox& bb = mesh_.bounds();
        const scalar tol = 1e-9*max(bb.span().z(), VSMALL);

        // every cell bound of every processor, sorted and merged within tol
        List<scalar> all(zlo);
        all.append(zhi);
        List<List<scalar>> gathered(Pstream::nProcs());
        gathered[Pstream::myProcNo()] = all;
        Pstream::gatherList(gathered);
        Pstream::scatterList(gathered);
        DynamicList<scalar> merged;
        {
            SortableList<scalar> s(ListListOps::combine<List<scalar>>(gathered, accessOp<List<scalar>>()));
            for (const scalar z : s)
            {
                if (merged.empty() || z - merged.last() > tol) merged.append(z);
            }
        }
        faces_.transfer(merged);
        if (faces_.size() < 2)
        {
            FatalErrorInFunction
                << "layered theta: the mesh has no cell layers along z" << exit(FatalError);
        }

        // each cell must span exactly one layer
        cellLayer_.setSize(mesh_.nCells());
        layerVolume_.setSize(faces_.size() - 1, Zero);
        forAll(zlo, celli)
        {
            const label a = faceIndex(zlo[celli], tol), b = faceIndex(zhi[celli], tol);
            if (a < 0 || b != a + 1)
            {
                FatalErrorInFunction
                    << "layered theta: cell " << celli << " spans z in [" << zlo[celli] << ", "
                    << zhi[celli] << "], which is not one layer of the mesh; DPMFoamLayered needs a mesh "
                    << "of horizontal cell layers (e.g. a blockMesh cuboid)" << exit(FatalError);
            }
            cellLayer_[celli] = a;
            layerVolume_[a] += mesh_.V()[celli];
        }
        reduce(layerVolume_, sumOp<scalarField>());

        Info<< "layered theta: " << layerVolume_.size() << " cell layers between z = "
            << faces_.first() << " and " << faces_.last() << endl;
    }


    label nLayers() const { return layerVolume_.size(); }
    const scalarField& layerFaces() const { return faces_; }
    const scalarField& layerVolume() const { return layerVolume_; }
    const labelList& cellLayer() const { return cellLayer_; }


    //- fraction of a sphere's volume below z = zc + h (0 at h <= -r, 1 at h >= r)
    static scalar fractionBelow(const scalar h, const scalar r)
    {
        if (h <= -r) return 0;
        if (h >= r) return 1;
        const scalar s = h/r;
        return 0.5 + 0.25*s*(3 - s*s);
    }


    //- particle volume of each layer, summed over all processors
    template<class CloudType>
    scalarField layerSolidVolume(const CloudType& cloud) const
    {
        const label n = nLayers();
        scalarField vs(n, Zero);
        for (const auto& p : cloud)
        {
            const scalar zc = p.position().z();
            const scalar r = 0.5*p.d();
            const scalar v = p.nParticle()*p.volume();
            // the layers [k, k1] the sphere [zc - r, zc + r] intersects (the lowest and
            // highest layers take what lies beyond the mesh's z bounds)
            label k = 0;
            while (k < n - 1 && faces_[k + 1] <= zc - r) ++k;
            scalar below = 0;       // fraction counted in the layers under k
            for (; k < n; ++k)
            {
                const scalar top = (k == n - 1) ? 1 : fractionBelow(faces_[k + 1] - zc, r);
                vs[k] += v*(top - below);
                below = top;
                if (top >= 1) break;
            }
        }
        reduce(vs, sumOp<scalarField>());
        return vs;
    }


    //- the layered theta field (same name, dimensions and patch type as
    //  KinematicCloud::theta())
    template<class CloudType>
    tmp<volScalarField> theta(const CloudType& cloud) const
    {
        tmp<volScalarField> ttheta
        (
            new volScalarField
            (
                IOobject
                (
                    cloud.name() + ":theta",
                    mesh_.time().timeName(),
                    mesh_,
                    IOobject::NO_READ,
                    IOobject::NO_WRITE,
                    false
                ),
                mesh_,
                dimensionedScalar(dimless, Zero),
                extrapolatedCalculatedFvPatchScalarField::typeName
            )
        );
        volScalarField& theta = ttheta.ref();
        const scalarField vs(layerSolidVolume(cloud));
        forAll(cellLayer_, celli)
        {
            theta[celli] = vs[cellLayer_[celli]]/layerVolume_[cellLayer_[celli]];
        }
        theta.correctBoundaryConditions();
        return ttheta;
    }


    //- one log line: the solid volume that alphac holds, sum (1 - alphac) V, against
    //  the cloud's volume, and the cells where alphac was clipped at alphacMin
    template<class CloudType>
    void report(const CloudType& cloud, const volScalarField& alphac, const scalar alphacMin) const
    {
        scalar vCloud = 0;
        for (const auto& p : cloud) vCloud += p.nParticle()*p.volume();
        scalar vField = 0;
        label clipped = 0;
        forAll(alphac, celli)
        {
            vField += (1 - alphac[celli])*mesh_.V()[celli];
            if (alphac[celli] <= alphacMin) ++clipped;
        }
        reduce(vCloud, sumOp<scalar>());
        reduce(vField, sumOp<scalar>());
        reduce(clipped, sumOp<label>());
        Info<< "layered theta: solid volume " << vField << " cloud volume " << vCloud
            << " relative difference " << (vField - vCloud)/max(vCloud, VSMALL)
            << " cells at alphaMax " << clipped << endl;
    }
};

} // End namespace Foam

#endif

// ************************************************************************* //
